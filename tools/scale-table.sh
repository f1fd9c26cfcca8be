#!/bin/bash
# The scale table of docs/performance.md: Scale/<solver>/N (bench/micro/scale_benchmark.cc)
# for every solver, each solver in its own process so that peak_rss_mb is that solver's.
#   bash tools/scale-table.sh [SOLVER...]     (default: every registered solver)
set -euo pipefail
cd "$(dirname "$0")/.."
solvers=("$@")
if [ ${#solvers[@]} -eq 0 ]; then
  mapfile -t solvers < <(./build/jointbench solvers | awk '/^[a-z]+-[a-z0-9-]+/ {print $1}')
fi
for s in "${solvers[@]}"; do
  ./build/jointbench_micro --benchmark_filter="Scale/$s/" --benchmark_format=console 2>/dev/null |
    grep "^Scale/" || echo "Scale/$s: failed"
done
