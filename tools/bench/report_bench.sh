#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The report of a 100 km run: time (process start included, as a user pays it) and file size.
# The issue asks for under 1 s and under 5 MB.
#   tools/bench/report_bench.sh [BUILD_DIR]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$here/build}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
tw="$build/trackwave"
"$build/tools/make_sample_data" --plain "$work/run100.csv" 100000 >/dev/null
# Two defects so that the report has findings to plot: a 110 m long wave and a short dip.
/usr/bin/python3 - "$work/run100.csv" <<'PY'
import math, sys
p = sys.argv[1]
out = []
with open(p) as f:
    for line in f:
        if line[0].isdigit():
            v = line.rstrip("\n").split(",")
            c = float(v[0])
            w = 0.0
            for start in (30000.0, 61000.0, 87000.0):
                if start <= c < start + 330:
                    w += 6.5 * math.sin(2 * math.pi * (c - start) / 110)
            v[1] = f"{float(v[1]) + w:.3f}"
            v[2] = f"{float(v[2]) + w:.3f}"
            line = ",".join(v) + "\n"
        out.append(line)
with open(p, "w") as f:
    f.writelines(out)
PY
"$tw" ingest "$work/run100.csv" --db "$work/b.db" --line BENCH --date 2026-12-01 >/dev/null
"$tw" analyze --db "$work/b.db" --all --thresholds "$here/sample_data/thresholds_paper_table3.csv" \
  --limits "$here/sample_data/limits_example.csv" --line-speed-kmh 350 \
  --vehicle "$here/sample_data/vehicles/crh380.toml" >/dev/null  # the report then plots the response too
best=999
for k in 1 2 3 4 5; do
  t0=$(date +%s.%N)
  "$tw" report --db "$work/b.db" --run 1 --out "$work/r.html" -q
  t1=$(date +%s.%N)
  best=$(echo "$t0 $t1 $best" | awk '{d = $2 - $1; print (d < $3 ? d : $3)}')
done
findings=$("$tw" findings --db "$work/b.db" --format csv | tail -n +2 | wc -l)
size=$(stat -c %s "$work/r.html")
echo "report of a 100 km run ($findings findings): best of 5: ${best} s, $(awk -v s="$size" 'BEGIN {printf "%.2f", s / 1048576}') MB"
