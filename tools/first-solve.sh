#!/bin/bash
# The first solve in a fresh process (docs/performance.md, "The first solve in a process"):
# runs `jointbench solve SCENE --elements N` in RUNS fresh processes and prints, per run, the
# solve's wall_seconds and the one-off setup_seconds of its JSON, in ms.
#   bash tools/first-solve.sh [SCENE] [N] [RUNS] [SOLVER]
#   (default: data/scenes/cantilever_moment.yaml, 1 element, 5 runs, the scene's solver)
set -euo pipefail
cd "$(dirname "$0")/.."
scene=${1:-data/scenes/cantilever_moment.yaml}
n=${2:-1}
runs=${3:-5}
solver=()
[ -n "${4:-}" ] && solver=(--solver "$4")
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "run  wall_ms  setup_ms"
for i in $(seq "$runs"); do
  ./build/jointbench solve "$scene" --elements "$n" "${solver[@]}" --json "$out/s.json" \
    > "$out/log" 2>&1 || { cat "$out/log"; exit 1; }
  /usr/bin/python3 -c "import json, sys; s = json.load(open(sys.argv[1]))['solver']
print('%3d  %7.4f  %8.4f' % (int(sys.argv[2]), 1e3 * s['wall_seconds'], 1e3 * s['setup_seconds']))" \
    "$out/s.json" "$i"
done
