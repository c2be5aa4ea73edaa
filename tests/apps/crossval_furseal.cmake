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
