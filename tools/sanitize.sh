#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The sanitizer and fuzzing job of CI:
#   1. builds the library, the command line, the tests and the libFuzzer target with clang,
#      AddressSanitizer and UndefinedBehaviorSanitizer (undefined behaviour is fatal) in
#      ./build-san (Release, so that the test suite stays within CI's time);
#   2. runs the test suite there (ctest -LE long);
#   3. runs jointbench_fuzz_scene on the scene and suite readers and the model builder for
#      JB_FUZZ_SECONDS (default 60) seconds, seeded with data/scenes, data/extremes and
#      data/suites; a crash leaves its input in build-san/fuzz-artifacts/ (copy it to
#      tests/fuzz/crashes/ with the fix: fuzz_regression_test.cc replays that folder).
#   bash tools/sanitize.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh --sanitizers
cmake -S . -B build-san -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ \
      -DJB_SANITIZE=ON -DJB_FUZZ=ON >/dev/null
cmake --build build-san -j"$(nproc)"
export ASAN_OPTIONS=abort_on_error=1:detect_leaks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# The end-to-end sweeps that take over 3 s in Release (10 to 50 times that under the
# sanitizers: the quick race, the signal-and-resume runs, the N = 1e4 measure, the explicit
# flows' step counts, the 200 random chains of the property test, each under three solvers) run in
# the Release job only.
heavy='Race.QuickRace|Interrupt.SignalLeaves|ConvergenceMeasure.CertifiesStiff|GradientFlow.H1IterationCount|RandomChains\.'
# The atomic-write tests check the file protocol of the Release binary with a preloaded write()
# (tests/support/write_stall.cc); under ASan write() is the sanitizer's interceptor first, which
# is not what they test.
protocol='AtomicWrite\.'
ctest --test-dir build-san --output-on-failure -j"$(nproc)" -LE long -E "$heavy|$protocol"
corpus=build-san/fuzz-corpus
rm -rf "$corpus" build-san/fuzz-artifacts
mkdir -p "$corpus" build-san/fuzz-artifacts
cp data/scenes/*.yaml data/extremes/*.yaml data/suites/*.yaml "$corpus"/
find tests/fuzz/crashes -type f ! -name '.keep' -exec cp {} "$corpus"/ \;
./build-san/jointbench_fuzz_scene -max_total_time="${JB_FUZZ_SECONDS:-60}" -timeout=10 \
    -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1 \
    -artifact_prefix=build-san/fuzz-artifacts/ "$corpus"
echo "sanitize: tests and ${JB_FUZZ_SECONDS:-60} s of fuzzing passed"
