#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs what is missing, builds, and runs the test suite (ctest, without the `long` label).
# Every skipped or not-run test is listed at the end, with ctest's reason.
# JB_NO_SKIP=1 (as in .ci/run): a skip fails, since every skip of this suite is for something
# missing (latexmk, python3-vtk9, the Python module), which CI installs; pytest's skips fail
# their ctest entry (tests/python/conftest.py), ctest's own (GTEST_SKIP, a test not run) fail
# here, and so does a Python test file that is not registered at all (pybind11 missing).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
log=build/ctest-last.log
rc=0
ctest --test-dir build --output-on-failure -j"$(nproc)" -LE long 2>&1 | tee "$log" ||
  rc=${PIPESTATUS[0]}
# ctest's closing list: "The following tests did not run:" then "  N - NAME (Skipped)" lines.
skipped=$(sed -n '/^The following tests did not run:/,/^$/p' "$log" | grep -E '^\s+[0-9]+ - ' ||
  true)
if [[ -n "$skipped" ]]; then
  echo "run-tests: tests skipped or not run:"
  echo "$skipped"
fi
if [[ "${JB_NO_SKIP:-0}" == 1 ]]; then
  for t in python.module python.figures python.vtk python.atomic_writes python.plugin \
           python.history_report; do
    if ! ctest --test-dir build -N -R "^${t//./\\.}\$" | grep -q '^Total Tests: 1$'; then
      echo "run-tests: FAILED: ctest has no test $t (the Python module was not built?)" >&2
      [[ $rc -ne 0 ]] || rc=1
    fi
  done
  if [[ -n "$skipped" ]]; then
    echo "run-tests: FAILED: $(wc -l <<<"$skipped") tests skipped or not run (JB_NO_SKIP=1:" \
      "a skip hides a test that did not run)" >&2
    [[ $rc -ne 0 ]] || rc=1
  fi
fi
exit "$rc"
