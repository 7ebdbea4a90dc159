#!/usr/bin/env bash
# The whole test suite N times (default 10) while `stress --cpu 4` keeps every core busy, to
# find tests that depend on timing or scheduling. Prints pass or fail per run (with the failed
# tests) and the total; exit 0 only if every run passed, 1 if one failed, 2 for a bad N.
#   tools/stress.sh [N]        logs: build/stress/run-K.log
# Installs Debian's `stress` if it is missing (apt-get, needs root or sudo). docs/testing.md.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
n="${1:-10}"
if ! [[ "$n" =~ ^[1-9][0-9]*$ ]]; then
  echo "tools/stress.sh: N = \"$n\": expected the number of runs, a whole number from 1" >&2
  exit 2
fi
if ! command -v stress >/dev/null; then
  if [ "$(id -u)" -eq 0 ]; then apt-get install -y stress; else sudo apt-get install -y stress; fi
fi
tools/setup.sh  # builds once; the runs below only test
logs=build/stress
mkdir -p "$logs"
# Its own process group (setsid), so that the workers it forks end with it.
setsid stress --cpu 4 --timeout 86400 >/dev/null 2>&1 &
stress_pid=$!
trap 'kill -- "-$stress_pid" 2>/dev/null || true; wait "$stress_pid" 2>/dev/null || true' EXIT
failed=0
for k in $(seq 1 "$n"); do
  log="$logs/run-$k.log"
  start=$(date +%s)
  if ctest --test-dir build --output-on-failure -j "$(nproc)" --timeout 600 >"$log" 2>&1; then
    status=passed
  else
    status=FAILED
    failed=$((failed + 1))
  fi
  summary=$(grep -E "tests passed" "$log" || echo "no ctest summary")
  echo "run $k of $n: $status: $summary, $(($(date +%s) - start)) s ($log)"
  if [ "$status" = FAILED ]; then grep -E "^[[:space:]]+[0-9]+ - " "$log" | sed 's/^/    /' || true; fi
done
echo "$((n - failed)) of $n runs passed under stress --cpu 4 on $(nproc) cores"
[ "$failed" -eq 0 ]
