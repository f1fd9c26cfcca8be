#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs what is missing, builds, and runs the main job. Until the suite runner
# (`jointbench run`) exists, the main job solves every shipped example scene and writes
# results/<scene>.json.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
mkdir -p results
status=0
for scene in data/scenes/*.yaml; do
  name=$(basename "$scene" .yaml)
  ./build/jointbench solve "$scene" --json "results/$name.json" || status=1
done
exit $status
