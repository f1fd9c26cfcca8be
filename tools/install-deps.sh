#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs, with apt-get, the Debian packages jointbench needs and that are missing.
# Idempotent: installs nothing when everything is there. Run as root (or with sudo).
set -euo pipefail
packages=(build-essential cmake git libeigen3-dev libceres-dev libgsl-dev libgtest-dev
          libbenchmark-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev python3-matplotlib)
# --sanitizers: also clang and its runtime libraries (ASan, UBSan, libFuzzer) for tools/sanitize.sh
if [ "${1:-}" = "--sanitizers" ]; then
  packages+=(clang libclang-rt-dev)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
