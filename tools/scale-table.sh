#!/bin/bash
# The scale tables of docs/performance.md (bench/micro/scale_benchmark.cc): Scale/<solver>/N
# (a cantilever of N elements) or, with --joints, ScaleJoints/<solver>/B (a chain of B beams
# and B - 1 pivot joints), for every solver, each solver in its own process so that
# peak_rss_mb is that solver's.
#   bash tools/scale-table.sh [--joints] [SOLVER...]     (default: every registered solver)
set -euo pipefail
cd "$(dirname "$0")/.."
bench=Scale
if [ "${1:-}" = "--joints" ]; then
  bench=ScaleJoints
  shift
fi
solvers=("$@")
if [ ${#solvers[@]} -eq 0 ]; then
  mapfile -t solvers < <(./build/jointbench solvers | awk '/^[a-z]+-[a-z0-9-]+/ {print $1}')
fi
for s in "${solvers[@]}"; do
  ./build/jointbench_micro --benchmark_filter="^$bench/$s/" --benchmark_format=console 2>/dev/null |
    grep "^$bench/" || echo "$bench/$s: failed"
done
