#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# A 1000 km night, twice: ten 100 km files of ten lines into an empty database (the first night:
# every run is its line's reference), then the next night's ten repeat runs of the same lines
# into that database (each aligned to its reference and analysed on aligned chainage, the usual
# night), each with --jobs 2 and --jobs 1. Prints wall time, max RSS and database size.
#   tools/bench/night.sh [REPEATS]      (default 3)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$here"
repeats="${1:-3}"
[ -x build/trackwave ] && [ -x build/tools/make_sample_data ] || tools/setup.sh
mkdir -p build/bench/night1 build/bench/night2
a=build/bench/line_100km.csv
[ -f "$a" ] || build/tools/make_sample_data --plain "$a" 99999.75
for k in 0 1 2 3 4 5 6 7 8 9; do
  # Line k; the repeat run a month later reads 3 m long (an odometer offset), so a new hash.
  f1=build/bench/night1/line_$k.csv f2=build/bench/night2/line_$k.csv
  [ -f "$f1" ] || awk -v k="$k" '/^# line:/ { print "# line: HSR-" k; next } { print }' "$a" >"$f1"
  [ -f "$f2" ] || awk -F, -v k="$k" 'BEGIN { OFS = "," } /^# line:/ { print "# line: HSR-" k; next }
    /^# date:/ { print "# date: 2026-12-18"; next } /^#/ || /^chainage/ { print; next }
    { $1 = sprintf("%.2f", $1 + 3.0); print }' "$a" >"$f2"
done
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# FFT plans measured for this machine first, as docs/operations.md has it (`trackwave tune-fft`),
# into the run's own wisdom file (the user's ~/.cache is left alone).
export TRACKWAVE_FFT_WISDOM="$work/fftw-wisdom"
build/trackwave tune-fft -q >/dev/null
# night JOBS INBOX_SOURCE DB: one batch of the ten files into DB; prints "wall_s max_rss_mib".
night() {
  rm -rf "$work/in" "$work/done" "$work/q"
  mkdir -p "$work/in"
  cp "$2"/*.csv "$work/in/"
  local t0 t1
  t0=$(date +%s%N)
  /usr/bin/time -f "%M" -o "$work/time" build/trackwave batch --inbox "$work/in" --db "$3" --done "$work/done" \
    --quarantine "$work/q" --thresholds sample_data/thresholds_paper_table3.csv --line-speed-kmh 350 --jobs "$1" -q \
    >"$work/out" || { cat "$work/out"; exit 1; }
  t1=$(date +%s%N)
  [ "$(grep -c "ingested" "$work/out")" -ge 1 ] || { cat "$work/out"; exit 1; }
  echo "$(( (t1 - t0) / 1000 ))e-6 $(( $(cat "$work/time") / 1024 ))"
}
echo "machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg), $(date -u +%FT%TZ)"
for jobs in 2 1; do
  : >"$work/n1"
  : >"$work/n2"
  for ((i = 1; i <= repeats; i++)); do
    rm -f "$work"/t.db*
    night "$jobs" build/bench/night1 "$work/t.db" >>"$work/n1"
    night "$jobs" build/bench/night2 "$work/t.db" >>"$work/n2"
    aligned=$(/usr/bin/python3 -c 'import sqlite3, sys; print(sqlite3.connect(sys.argv[1]).execute("SELECT count(*) FROM run_alignments").fetchone()[0])' "$work/t.db")
  done
  size=$(( $(stat -c %s "$work/t.db") / 1000000 ))
  /usr/bin/python3 - "$work" "$jobs" "$aligned" "$size" <<'PY'
import statistics, sys
d, jobs, aligned, size = sys.argv[1:]
for name, what in (("n1", "first night (10 new lines, 1000 km)"), ("n2", f"next night (10 repeat runs, {aligned} aligned)")):
    rows = [l.split() for l in open(f"{d}/{name}") if l.strip()]
    wall = [float(r[0]) for r in rows]
    rss = [int(r[1]) for r in rows]
    print(f"--jobs {jobs}, {what}: wall {statistics.median(wall):.2f} s median of {len(wall)} "
          f"({min(wall):.2f}-{max(wall):.2f}), max RSS {max(rss)} MiB")
print(f"--jobs {jobs}: database after both nights {size} MB")
PY
done
