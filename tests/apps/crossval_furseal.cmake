# Cross-validation on the real fur seal recording (no dense ground truth): hold out every 2nd fix inside the
# sensor window, correct with the rest, score at the held-out fixes. The speed model comes from outside, as it must
# for an animal without dense GPS.
include(${CMAKE_CURRENT_LIST_DIR}/lib/cli.cmake)
set(toml ${DATA}/fixtures/furseal-trackreconstruction/deployment.toml)
foreach(method dcdr smoother)
  reckon_run(EXPECT_RC 0 ARGS run ${toml} --method ${method} --speed-model 1.5,0.5 --cross-validate 2
             --out ${TMP}/${method} OUT_VAR out)
  reckon_expect_contains("${out}" "cross-validation" "${method} cross-validation is reported")
  reckon_expect_file(${TMP}/${method}/track.csv)
  reckon_expect_file(${TMP}/${method}/run.json)
  file(READ ${TMP}/${method}/run.json record)
  string(JSON held GET "${record}" results cross_validation held_out)
  if(held LESS 1)
    message(FATAL_ERROR "${method}: no fix was held out")
  endif()
endforeach()
reckon_expect_file(${TMP}/smoother/fixes.csv)
reckon_expect_file(${TMP}/smoother/bias.csv)

# The real fixture's verdict (issue 9: on the shipped real recordings the smoother at most 0.9 x DCDR): the same
# speed model, the same kept fixes, scored at the same held-out fixes.
file(READ ${TMP}/dcdr/run.json dcdr_record)
file(READ ${TMP}/smoother/run.json smoother_record)
string(JSON dcdr_rms GET "${dcdr_record}" results cross_validation rms_m)
string(JSON smoother_rms GET "${smoother_record}" results cross_validation rms_m)
execute_process(COMMAND ${CMAKE_COMMAND} -E echo "fur seal: smoother ${smoother_rms} m, DCDR ${dcdr_rms} m")
# 0.9 x DCDR in whole metres (CMake's math is integer): 10 x smoother <= 9 x DCDR.
string(REGEX REPLACE "\\..*" "" s_int "${smoother_rms}")
string(REGEX REPLACE "\\..*" "" d_int "${dcdr_rms}")
math(EXPR s10 "${s_int} * 10")
math(EXPR d9 "${d_int} * 9")
if(s10 GREATER d9)
  message(FATAL_ERROR "fur seal cross-validation: smoother ${smoother_rms} m is above 0.9 x DCDR's ${dcdr_rms} m")
endif()
