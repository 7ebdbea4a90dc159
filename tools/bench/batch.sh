#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The nightly work on 100 km files: `trackwave batch` (ingest + analysis against a threshold
# table + Welch PSD of 4 channels, all stored in SQLite) against the pandas/SciPy script
# (tools/bench/pipeline_numpy.py: read, 4 PSDs, D1/D2/D3 and sensitive-band zero-phase filters,
# 200 m statistics), side by side and alternately in one run, each a fresh process (start-up
# included); then two 100 km files with --jobs 1 against --jobs 2. Figures go to
# docs/performance.md by hand.
#   tools/bench/batch.sh [REPEATS]      (default 5)
# On a machine shared with other work, TRACKWAVE_BENCH_RT=1 (as root) runs every measured process
# under round-robin real-time priority (chrt -r 50, 3 ms slices), so that other processes'
# builds do not take its cores: wall times then come close to those of an idle machine. Two
# things differ under it: the batch leaves real-time priorities alone, so the files behind the
# writer's next are not lowered (docs/commands.md, batch --jobs), and real-time threads on both
# cores hold off the kernel's writeback threads during a commit. The figures that count are
# those at normal priority on an idle machine.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$here"
repeats="${1:-5}"
[ -x build/trackwave ] && [ -x build/tools/make_sample_data ] || tools/setup.sh
mkdir -p build/bench
a=build/bench/line_100km.csv
b=build/bench/line_100km_b.csv
[ -f "$a" ] || build/tools/make_sample_data --plain "$a" 99999.75
# A second night's file of another line: the same rows 200 km further on, so a new hash.
[ -f "$b" ] || awk -F, 'BEGIN { OFS = "," } /^# line:/ { print "# line: HSR-B"; next }
  /^#/ || /^chainage/ { print; next } { $1 = sprintf("%.2f", $1 + 200000); print }' "$a" >"$b"
rt=()
if [ "${TRACKWAVE_BENCH_RT:-0}" = 1 ]; then
  echo 3 >/proc/sys/kernel/sched_rr_timeslice_ms
  rt=(chrt -r 50)
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
thresholds=sample_data/thresholds_paper_table3.csv
# FFT plans measured for this machine first, as docs/operations.md has it (`trackwave tune-fft`),
# into the run's own wisdom file (the user's ~/.cache is left alone).
export TRACKWAVE_FFT_WISDOM="$work/fftw-wisdom"
build/trackwave tune-fft -q >/dev/null

# batch JOBS|default FILE...: prints "wall_s max_rss_kib user_s sys_s" of one fresh batch into an empty
# database.
batch() {
  local jobs=()
  [ "$1" = default ] || jobs=(--jobs "$1")
  shift
  rm -rf "$work/in" "$work/done" "$work/q" "$work"/t.db*
  mkdir -p "$work/in"
  cp "$@" "$work/in/"
  local t0 t1
  t0=$(date +%s%N)
  "${rt[@]}" /usr/bin/time -f "%M %U %S" -o "$work/time" build/trackwave batch --inbox "$work/in" --db "$work/t.db" \
    --done "$work/done" --quarantine "$work/q" --thresholds "$thresholds" --line-speed-kmh 350 "${jobs[@]}" -q \
    >"$work/out" || { cat "$work/out"; exit 1; }
  t1=$(date +%s%N)
  echo "$(( (t1 - t0) / 1000 ))e-6 $(cat "$work/time")"
}
python_script() {
  local t0 t1
  t0=$(date +%s%N)
  "${rt[@]}" /usr/bin/time -f "%M %U %S" -o "$work/time" /usr/bin/python3 tools/bench/pipeline_numpy.py "$a" >/dev/null
  t1=$(date +%s%N)
  echo "$(( (t1 - t0) / 1000 ))e-6 $(cat "$work/time")"
}

echo "machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg), $(date -u +%FT%TZ), measured processes at ${rt[*]:-normal} priority"
echo "samples of one file: $(( $(grep -vc '^#' "$a") - 1 )) rows x 7 channels x 8 bytes"
: >"$work/one"
: >"$work/py"
: >"$work/j1"
: >"$work/j2"
for ((i = 1; i <= repeats; i++)); do
  batch default "$a" >>"$work/one"  # as a user runs it: --jobs = the cores
  python_script >>"$work/py"
  batch 1 "$a" "$b" >>"$work/j1"
  batch 2 "$a" "$b" >>"$work/j2"
done
/usr/bin/python3 - "$work" <<'PY'
import statistics, sys
d = sys.argv[1]
def load(name):
    rows = [l.split() for l in open(f"{d}/{name}") if l.strip()]
    return [float(r[0]) for r in rows], [int(r[1]) / 1024 for r in rows]
def cpu(name):
    return [float(l.split()[2]) + float(l.split()[3]) for l in open(f"{d}/{name}") if l.strip()]
one, one_mem = load("one"); py, py_mem = load("py"); j1, _ = load("j1"); j2, j2_mem = load("j2")
med = statistics.median
samples_mib = 400000 * 7 * 8 / 2**20
print(f"trackwave batch, one 100 km file: wall {med(one):.3f} s median of {len(one)} "
      f"({min(one):.3f}-{max(one):.3f}), max RSS {max(one_mem):.1f} MiB = {max(one_mem) / samples_mib:.2f}x "
      f"the {samples_mib:.1f} MiB of samples")
print(f"pandas/SciPy script:               wall {med(py):.3f} s median ({min(py):.3f}-{max(py):.3f}), "
      f"max RSS {max(py_mem):.1f} MiB")
print(f"ratio (script / batch), medians: {med(py) / med(one):.1f}x; median of the paired runs "
      f"{med([p / o for p, o in zip(py, one)]):.1f}x; paired runs: " + ", ".join(f"{p / o:.1f}" for p, o in zip(py, one)))
print(f"CPU time (user + sys), medians: batch {med(cpu('one')):.3f} s, script {med(cpu('py')):.3f} s: "
      f"{med(cpu('py')) / med(cpu('one')):.1f}x (less sensitive to other load than wall time)")
print(f"two 100 km files: --jobs 1 {med(j1):.3f} s, --jobs 2 {med(j2):.3f} s median; "
      f"ratio {med(j2) / med(j1):.2f}, median of the paired runs {med([b / a for a, b in zip(j1, j2)]):.2f} (paired: "
      + ", ".join(f"{b / a:.2f}" for a, b in zip(j1, j2)) + ")"
      f"; max RSS with --jobs 2 {max(j2_mem):.1f} MiB")
PY
