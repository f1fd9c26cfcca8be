#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs, with apt-get, the Debian packages jointbench needs and that are missing.
# Idempotent: installs nothing when everything is there. Run as root (or with sudo).
# Flags (combinable, in any order):
#   --sanitizers  also clang and its runtime libraries (ASan, UBSan, libFuzzer), for
#                 tools/sanitize.sh
#   --slurm       also Slurm (slurm-wlm: slurmctld, slurmd, the client commands) and munge, for
#                 tools/slurm-local.sh; the packages' own services are not started during the
#                 installation (tools/slurm-local.sh starts private daemons)
#   --paper       also latexmk and the smallest TeX Live that builds paper/jointbench.tex
#                 (tests/python/test_figures.py): texlive-latex-base (pdflatex, the T1 EC fonts,
#                 geometry, graphicx, inputenc) and texlive-latex-recommended (booktabs); about
#                 90 s and 250 MB
#   --report      also chromium, in which tests/python/test_history_report.py opens the page of
#                 `jointbench history report` headless (about 100 s and 350 MB)
#   --ci          everything .ci/run needs, so that no test skips there: --sanitizers --slurm
#                 --paper --report
set -euo pipefail
packages=(build-essential cmake git libeigen3-dev libceres-dev libgsl-dev libgtest-dev
          libbenchmark-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev python3-matplotlib
          pybind11-dev python3-dev python3-numpy python3-pytest python3-vtk9 clang-format
          libsqlite3-dev)
slurm=0
for arg in "$@"; do
  case "$arg" in
    --sanitizers) packages+=(clang libclang-rt-dev) ;;
    --slurm) packages+=(slurm-wlm slurmctld slurmd slurm-client munge); slurm=1 ;;
    --paper) packages+=(latexmk texlive-latex-base texlive-latex-recommended) ;;
    --report) packages+=(chromium) ;;
    --ci) packages+=(clang libclang-rt-dev slurm-wlm slurmctld slurmd slurm-client munge latexmk
                     texlive-latex-base texlive-latex-recommended chromium); slurm=1 ;;
    *) echo "install-deps: unknown flag '$arg' (expected --sanitizers, --slurm, --paper, --report, --ci)" >&2
       exit 2 ;;
  esac
done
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
# Keep munged, slurmctld and slurmd from being started by the packages' maintainer scripts: a
# policy-rc.d that denies every start, removed again afterwards (left alone if one exists).
if [ "$slurm" = 1 ] && [ ! -e /usr/sbin/policy-rc.d ]; then
  trap '$SUDO rm -f /usr/sbin/policy-rc.d' EXIT
  printf '#!/bin/sh\nexit 101\n' | $SUDO tee /usr/sbin/policy-rc.d >/dev/null
  $SUDO chmod 755 /usr/sbin/policy-rc.d
fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
