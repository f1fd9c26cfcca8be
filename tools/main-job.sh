#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs what is missing, builds, and runs the main job: the built-in default benchmark suite
# (every analytic case x every solver x meshes 8..1024 x tolerances 1e-4..1e-12) on all cores,
# into results/default (runs.csv, run.json, summary.txt), and prints the summary table.
# Extra arguments go to `jointbench run` (e.g. --resume results/default).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
./build/jointbench run --out results/default --jobs "$(nproc)" "$@"
