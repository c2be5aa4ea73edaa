#!/usr/bin/env bash
# Builds reckon (Release, warnings as errors) and runs the whole test suite through CTest, then a short fuzzing
# pass over every reader under AddressSanitizer and UndefinedBehaviorSanitizer (docs/fuzzing.md).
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
