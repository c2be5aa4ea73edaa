# `reckon run` draws the map beside its track (figure/track.png: the 1 Hz GPS, DR, the track with its 2-sigma region,
# the fixes), checked against the run's own track.csv by lib/check_run_figure.py; DR alone draws no second DR line;
# --no-figure writes no figure folder.
include(${CMAKE_CURRENT_LIST_DIR}/lib/cli.cmake)
reckon_copy_trial(${TMP}/t1)
find_program(PYTHON3 python3 REQUIRED)
foreach(method smoother dr)
  set(out ${TMP}/out_${method})
  file(REMOVE_RECURSE ${out})
  reckon_run(EXPECT_RC 0 ARGS run ${TMP}/t1/deployment.toml --method ${method} --speed-model 4,0.1
             --fixes-per-hour 12 --out ${out} OUT_VAR log)
  reckon_expect_contains("${log}" "figure/track.png" "run lists the figure it wrote")
  if(method STREQUAL "smoother")
    set(expect_dr 1)
  else()
    set(expect_dr 0)
  endif()
  execute_process(COMMAND ${PYTHON3} ${CMAKE_CURRENT_LIST_DIR}/lib/check_run_figure.py ${out} ${expect_dr}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE check ERROR_VARIABLE check_err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "run --method ${method}: the figure disagrees with track.csv:\n${check}${check_err}")
  endif()
endforeach()
set(out ${TMP}/out_none)
file(REMOVE_RECURSE ${out})
reckon_run(EXPECT_RC 0 ARGS run ${TMP}/t1/deployment.toml --method dcdr --speed-model 4,0.1 --fixes-per-hour 12
           --no-figure --out ${out} OUT_VAR log)
if(EXISTS ${out}/figure)
  message(FATAL_ERROR "run --no-figure wrote ${out}/figure")
endif()
