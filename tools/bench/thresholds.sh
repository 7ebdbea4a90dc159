#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The threshold table of issue 11 ("Speed": under 30 s on 2 cores): `trackwave thresholds` for the
# CRH380 at 200-400 km/h in steps of 10 (21 speeds) with the command's defaults (paper protocol,
# flexible CRTS III track, vertical, 40-200 m at 2 mm, amplitudes 1-6 mm, floor rounding) and
# --monotone, each run a fresh process. Prints wall, user and sys time and max RSS per run, the
# runs made and the monotone column. Figures go to docs/performance.md by hand.
#   tools/bench/thresholds.sh [REPEATS]      (default 1)
# On a machine shared with other work, TRACKWAVE_BENCH_RT=1 (as root) runs the measured process
# under round-robin real-time priority (chrt -r 50, 3 ms slices; the slice is set back to 100 ms
# at the end), so that other processes' builds do not take its cores.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$here"
repeats="${1:-1}"
[ -x build/trackwave ] || tools/setup.sh
work="$(mktemp -d)"
rt=()
if [ "${TRACKWAVE_BENCH_RT:-0}" = 1 ]; then
  echo 3 >/proc/sys/kernel/sched_rr_timeslice_ms
  rt=(chrt -r 50)
  trap 'echo 100 >/proc/sys/kernel/sched_rr_timeslice_ms; rm -rf "$work"' EXIT
else
  trap 'rm -rf "$work"' EXIT
fi
cmd=(build/trackwave thresholds --vehicle sample_data/vehicles/crh380.toml --speeds 200:400:10 --monotone --format json)
echo "machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg), $(date -u +%FT%TZ), ${rt[*]:-normal priority}"
echo "command: ${cmd[*]}"
for ((i = 1; i <= repeats; ++i)); do
  t0=$(date +%s%N)
  "${rt[@]}" /usr/bin/time -f "%U %S %M" -o "$work/time" "${cmd[@]}" >"$work/out" 2>"$work/err" || { cat "$work/err"; exit 1; }
  t1=$(date +%s%N)
  read -r user sys rss <"$work/time"
  echo "run $i: wall $(( (t1 - t0) / 1000000 )) ms, user ${user} s, sys ${sys} s, max RSS $(( rss / 1024 )) MiB"
done
/usr/bin/python3 - "$work/out" <<'EOF'
import json, sys
j = json.load(open(sys.argv[1]))
sweep = sum(p["simulated"] for p in j["sweep"])
print(f"rows: {len(j['rows'])}; wavelength-sweep runs: {sweep} of {len(j['sweep'])} grid points")
print("sensitive wavelength (m):", " ".join(f"{r['sensitive_wavelength_m']:g}" for r in j["rows"]))
print("refined (m):", " ".join(f"{r['sensitive_wavelength_continuous_m']:g}" for r in j["rows"]))
print("rounded amplitude (mm):", " ".join(f"{r['management_amplitude_rounded_mm']:g}" for r in j["rows"]))
print("monotone (mm):", " ".join(f"{r['management_amplitude_monotone_mm']:g}" for r in j["rows"]))
EOF
