#!/usr/bin/env bash
# The test suite under clang's AddressSanitizer, UndefinedBehaviorSanitizer and float-cast-overflow (docs/fuzzing.md,
# "The test suite under sanitizers"), in the tree the fuzz targets are built in: one instrumented build serves both,
# so fuzz/run.sh on the same folder then only links its targets.
#
#   scripts/test_sanitized.sh [BUILD_DIR (default build-fuzz)]
#
# Exits non-zero if a test fails or if any sanitizer wrote a report, even one a test did not see: the reports go to
# BUILD_DIR/sanitizer-reports/ (a test that expects a failing exit status cannot mistake one for its own), and are
# printed. RECKON_SANITIZE_LONG=1 runs the long tests left out below too.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-fuzz}
if [ ! -f "$build/CMakeCache.txt" ]; then
  CXX=clang++-14 CC=clang-14 cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DRECKON_FUZZ=ON > /dev/null
fi
cmake --build "$build" -j"$(nproc)"
reports="$(pwd)/$build/sanitizer-reports"
rm -rf "$reports"
mkdir -p "$reports"
# Left out unless RECKON_SANITIZE_LONG=1 (docs/fuzzing.md has each one's time under the sanitizers): the tests over
# 10 s in the release build, 7-19 times longer instrumented: the paper's whole study (PaperStudyTest,
# PaperCredibilityTest), the seed panel and the simulated study (cli.reporting_seeds, cli.compare_simulated), and
# the kill tests, which rerun `compare` tens of times (cli.faults, cli.kills). And the smoother's statistical tests
# over many simulated walks (25-60 s each instrumented), whose code lighter tests run under the sanitizers too: the
# held-out shape choice and its 1-sigma (Smoother.AShapesHeldOutRmsIsTheTrackOfTheOtherFixesAtEachHeldOutFix), the
# speed model's choice (Smoother.TheGivenSpeedModelIsHeldOnlyWhereTheHeldOutFixesPreferIt), the
# training (cli.run_trained), the speed curve (cli.speed_curve), the noise level and the shape's fit (the rest of
# tests/graph), and the recovery's sweep of a page of boundary offsets (128 recoveries of 144,000 epochs; the same
# layouts at a page's ends run instrumented in RecoverTrackBoundary.EachAwkwardLayoutAtEitherEndOfAPage).
long_tests='^(PaperStudyTest|PaperCredibilityTest)[.]|^cli[.](faults|kills|reporting_seeds|compare_simulated)$'
long_tests+='|^Smoother[.](TrainingMeasuresTheSpeedModelsSpreadAndTheNoiseLevel'
long_tests+='|AShortWalkSetsItsOwnNoiseLevelFromItsFewClosures'
long_tests+='|WhereItsFixesCanJudgeItTheShapeIsChosenByHeldOutFixes'
long_tests+='|AHandHeldWalkWithACompassThatErrsAcrossTrackStaysWithDcdrOrBetter'
long_tests+='|HeldOutFixesBringTheCircleOfAWalkWithExactFixesToItsNominalShare'
long_tests+='|WhereTheHandsSwayIsLargeTheHeldOutFixesKeepTheSpeedModelThatDcdrUses)$'
long_tests+='|^VedbaCurve[.]MakesTheTrainedSmootherBetterWhereTheSpeedBends$'
long_tests+='|^RecoverTrackBoundary[.]TheBoundaryFixAtEveryOffsetInAPage$'
exclude=(-E "$long_tests")
[[ "${RECKON_SANITIZE_LONG:-0}" == 1 ]] && exclude=()
status=0
ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:log_path=$reports/report" \
UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:log_path=$reports/report" \
  ctest --test-dir "$build" --output-on-failure -j"$(nproc)" "${exclude[@]}" || status=$?
if compgen -G "$reports/report*" > /dev/null; then
  for f in "$reports"/report*; do
    echo "=== sanitizer report $f"
    head -n 60 "$f"
  done
  echo "sanitizer reports: $(ls "$reports" | wc -l) (in $reports)" >&2
  status=1
fi
exit $status
