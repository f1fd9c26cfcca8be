#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Configures and builds jointbench in ./build (Release), after installing what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
