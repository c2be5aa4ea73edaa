#!/usr/bin/env bash
# Builds reckon (Release, warnings as errors) and runs the whole test suite through CTest, then a short fuzzing
# pass over every reader under AddressSanitizer and UndefinedBehaviorSanitizer (docs/fuzzing.md).
# RECKON_SANITIZE=1 adds the test suite built with GCC's ASan and UBSan in build-asan/, its long study tests left
# out (docs/fuzzing.md, "The test suite under sanitizers": it does not fit CI's time on this 2-core machine).
set -euo pipefail
cd "$(dirname "$0")/.."
"$(pwd)/scripts/install-deps.sh"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DRECKON_WERROR=ON > /dev/null
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)"
# CTest names a skipped test but not why; the tests that can be skipped say it in a line of their own.
grep -h "^SKIPPED: " build/Testing/Temporary/LastTest.log || true
# Every reader's fuzz target from its seed corpus for 15 s (clang; about 5 minutes with the instrumented build).
fuzz/run.sh "${RECKON_FUZZ_SECONDS:-15}" build-fuzz
if [[ "${RECKON_SANITIZE:-0}" == 1 ]]; then
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release -DRECKON_ASAN=ON -DRECKON_WERROR=ON > /dev/null
  cmake --build build-asan -j"$(nproc)"
  # Any report fails its test. Left out: the tests over 10 s in the release build (the paper's study, the seed
  # panel, the simulated studies, the kill tests), 5-10 times longer under the sanitizers.
  long_tests='^(PaperStudyTest|PaperCredibilityTest)[.]|^cli[.](faults|kills|reporting_seeds|compare_simulated)$'
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure -j"$(nproc)" -E "$long_tests"
fi
