#!/usr/bin/env bash
# Builds reckon (Release, warnings as errors) and runs the whole test suite through CTest; then the test suite again,
# built with clang's ASan, UBSan and float-cast-overflow in build-fuzz/ (the fuzz targets' tree, unity batches), any
# sanitizer report failing it (scripts/test_sanitized.sh; its long tests left out); then a short fuzzing pass over
# every reader under the same sanitizers (docs/fuzzing.md). RECKON_SANITIZE=0 leaves the sanitizer suite out (about
# 13 minutes less on 2 nearly idle cores: docs/fuzzing.md, "Where CI's time goes"). Each step prints its wall and
# CPU time.
set -euo pipefail
cd "$(dirname "$0")/.."
# step NAME COMMAND...: runs it, then prints its wall time and the CPU time of everything it ran.
step() {
  local TIMEFORMAT="time: $1: %0R s wall, %0U s user + %0S s sys (load at start $(cut -d' ' -f1 /proc/loadavg))"
  shift
  time "$@"
}
"$(pwd)/scripts/install-deps.sh"
# Unity batches outside graph/ and core/prep: CI builds from scratch, and the batches cost less than their sources
# one by one (CMakeLists.txt, RECKON_UNITY_RELEASE; docs/fuzzing.md, "Where CI's time goes").
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DRECKON_WERROR=ON -DRECKON_UNITY_RELEASE=ON > /dev/null
step "release build" cmake --build build -j"$(nproc)"
step "release tests" ctest --test-dir build --output-on-failure -j"$(nproc)"
# CTest names a skipped test but not why; the tests that can be skipped say it in a line of their own.
grep -h "^SKIPPED: " build/Testing/Temporary/LastTest.log || true
if [[ "${RECKON_SANITIZE:-1}" == 1 ]]; then
  step "sanitizer build and tests" scripts/test_sanitized.sh build-fuzz
fi
# Every reader's fuzz target from its seed corpus for 15 s (clang; the tree above if it was built).
step "fuzzing" fuzz/run.sh "${RECKON_FUZZ_SECONDS:-15}" build-fuzz
