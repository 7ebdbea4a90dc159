#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Speed and memory of trackwave against the NumPy/SciPy/pandas way, on the same 100 km file.
# Figures go to docs/performance.md by hand, with the date and machine.
#   tools/bench/run.sh
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$here"
TRACKWAVE_BENCHMARKS=ON tools/setup.sh
mkdir -p build/bench
file=build/bench/line_100km.csv
[ -f "$file" ] || build/tools/make_sample_data --plain "$file" 99999.75
echo "== Google Benchmark (steady state, one core for parsing)"
build/tools/bench/pipeline_benchmark --file "$file" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
echo "== frf response engine: 100 km of both rails and the alignment at 350 km/h (CPU time, real_time_factor)"
build/tools/bench/frf_benchmark --benchmark_filter=BM_Frf100km350 --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
echo "== pipeline once in a fresh process: parse + validate, Welch x4, D1/D2/D3/sensitive x4, 200 m sections"
for i in 1 2 3; do /usr/bin/time -f "wall %e s, max RSS %M KiB" build/tools/bench/pipeline_once "$file"; done
echo "== the same in NumPy/SciPy/pandas"
for i in 1 2 3; do /usr/bin/time -f "wall %e s, max RSS %M KiB" /usr/bin/python3 tools/bench/pipeline_numpy.py "$file"; done
echo "== trackwave CLI end to end (ingest into SQLite, psd x4, analyze)"
db=build/bench/bench.db
for i in 1 2 3; do
  rm -f "$db" "$db-wal" "$db-shm"
  start=$(date +%s.%N)
  build/trackwave ingest "$file" --db "$db" -q >/dev/null
  for c in ll_left ll_right al_left al_right; do build/trackwave psd --run 1 --db "$db" --channel "$c" -q >/dev/null; done
  build/trackwave analyze --db "$db" --run 1 --thresholds sample_data/thresholds_paper_table3.csv --line-speed-kmh 350 -q >/dev/null
  end=$(date +%s.%N)
  echo "wall $(echo "$end - $start" | bc) s"
done
