# `reckon simulate` ends with the command that shows the point of the tool (issue 11): a `run` with a sparse fix
# schedule drawn from the simulated 5 Hz GPS. The printed command is run as printed, and it must correct with a few
# fixes (12 per hour over 6 minutes: 2), not with the thousands of 5 Hz fixes a plain `run` would use.
include(${CMAKE_CURRENT_LIST_DIR}/lib/cli.cmake)
reckon_run(EXPECT_RC 0 ARGS simulate --out ${TMP}/sim --seed 3 --minutes 6 OUT_VAR out)
string(REGEX MATCH "next: reckon run ([^\n]*)" line "${out}")
if(NOT line)
  message(FATAL_ERROR "simulate printed no `next: reckon run` command:\n${out}")
endif()
reckon_expect_contains("${line}" "--fixes-per-hour 12" "the printed command draws a sparse schedule")
separate_arguments(next_args UNIX_COMMAND "${CMAKE_MATCH_1}")
reckon_run(EXPECT_RC 0 ARGS run ${next_args} OUT_VAR run_out)
reckon_expect_file(${TMP}/sim-run/run.json)
file(READ ${TMP}/sim-run/run.json record)
string(JSON fixes GET "${record}" results fixes)
if(fixes LESS 2 OR fixes GREATER 3)
  message(FATAL_ERROR "the printed run corrected with ${fixes} fixes; 12 per hour over 6 min is 2 (or 3)")
endif()
reckon_expect_contains("${run_out}" "vs 1 Hz GPS" "the printed run is scored against the GPS it was not given")

# A study: the printed command is `compare` on its manifest.
reckon_run(EXPECT_RC 0 ARGS simulate --study --out ${TMP}/study --seed 3 --individuals 1 --min-trials 1
           --max-trials 1 --minutes 2 OUT_VAR out)
reckon_expect_contains("${out}" "next: reckon compare ${TMP}/study/study.toml" "a study's next step is compare")
