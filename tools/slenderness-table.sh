#!/bin/bash
# The slenderness table of docs/performance.md: two_link_pivot.yaml with EA = GA scaled,
# every solver with its default options; steps and wall time per solve.
#   bash tools/slenderness-table.sh [N]        (N elements per beam, default 32)
set -euo pipefail
cd "$(dirname "$0")/.."
N=${1:-32}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
solvers=(newton-rtr ceres-equilibrium ceres-energy gradient-flow-h1 gradient-flow-l2)
header="| EA L²/EI"
for s in "${solvers[@]}"; do header+=" | $s"; done
echo "$header |"
echo "|---|---|---|---|---|---|"
for ea in 1.0e4 1.0e6 1.0e8 1.0e10; do
  sed "s/1.0e4/$ea/g" data/scenes/two_link_pivot.yaml > "$tmp/scene.yaml"
  row="| $ea"
  for s in "${solvers[@]}"; do
    if ./build/jointbench solve "$tmp/scene.yaml" --solver "$s" --elements "$N" \
         --json "$tmp/out.json" > /dev/null 2>&1 || [ -f "$tmp/out.json" ]; then
      row+=" | $(/usr/bin/python3 -c "import json; s = json.load(open('$tmp/out.json'))['solver']
print(('%d, %.3g ms' % (s['iterations'], 1e3 * s['wall_seconds'])) + ('' if s['status'] == 'converged' else ' (' + s['status'] + ')'))")"
    else
      row+=" | error"
    fi
    rm -f "$tmp/out.json"
  done
  echo "$row |"
done
