# One deployment that cannot be read never stops a study: `reckon compare` scores the rest, reports the one left out
# with its reason (standard error and summary.json "failures"), and exits with status 3 so that a script notices.
include(${CMAKE_CURRENT_LIST_DIR}/lib/cli.cmake)
file(COPY ${DATA}/sample/ DESTINATION ${TMP}/study)
# d02/t2's GPS file loses its header: a reading error naming the file.
file(WRITE ${TMP}/study/d02/t2/gps.csv "not,a,gps,file\n1,2,3,4\n")
reckon_run(EXPECT_RC 3 ARGS compare ${TMP}/study/study.toml --out ${TMP}/out --fixes-per-hour 12 --no-figures
           --no-smoother OUT_VAR out)
reckon_expect_contains("${out}" "left out of the study" "the failure is reported")
reckon_expect_contains("${out}" "d02/t2/deployment.toml" "the failed deployment is named")
reckon_expect_contains("${out}" "gps.csv" "the reason names the file")
reckon_expect_contains("${out}" "Table 1" "the rest are still scored and printed")
# --no-smoother trains no smoother: its prior widths are NaN and not printed as such.
string(FIND "${out}" "nan in log m" nan_widths)
if(NOT nan_widths EQUAL -1)
  message(FATAL_ERROR "compare --no-smoother printed the untrained smoother's prior widths as nan:\n${out}")
endif()
foreach(f table1.md summary.json sweep.csv run.json)
  reckon_expect_file(${TMP}/out/${f})
endforeach()
file(READ ${TMP}/out/summary.json summary)
string(JSON n LENGTH "${summary}" failures)
if(NOT n EQUAL 1)
  message(FATAL_ERROR "expected one failure in summary.json, got ${n}")
endif()
string(JSON stage GET "${summary}" failures 0 stage)
string(JSON who GET "${summary}" failures 0 deployment)
if(NOT stage STREQUAL "reading" OR NOT who MATCHES "d02/t2/deployment.toml$")
  message(FATAL_ERROR "failure recorded as ${stage} of ${who}")
endif()
# d01 and d03 keep one scored trial each beside their training trial; d02's remaining trial is its only one, so it
# trains and is scored.
string(JSON scored GET "${summary}" trials_scored)
if(NOT scored EQUAL 3)
  message(FATAL_ERROR "expected 3 trials scored without d02/t2, got ${scored}")
endif()

# When nothing can be read, there is no study: exit 2 with every reason.
file(COPY ${DATA}/sample/d01/t1/ DESTINATION ${TMP}/bad/only)
file(WRITE ${TMP}/bad/only/gps.csv "not,a,gps,file\n")
reckon_run(EXPECT_RC 2 ARGS compare ${TMP}/bad/only/deployment.toml --out ${TMP}/out_bad --no-figures OUT_VAR out)
reckon_expect_contains("${out}" "no deployment could be read" "an empty study is an error")
reckon_expect_contains("${out}" "gps.csv" "and gives the reason")

# A deployment the manifest lists but whose description is gone: that deployment fails (its manifest line named),
# the study and a batch over it go on.
file(COPY ${DATA}/sample/ DESTINATION ${TMP}/gone)
file(REMOVE ${TMP}/gone/d02/t1/deployment.toml)
reckon_run(EXPECT_RC 3 ARGS compare ${TMP}/gone/study.toml --out ${TMP}/out_gone --fixes-per-hour 12 --no-figures
           --no-smoother OUT_VAR out)
reckon_expect_contains("${out}" "study.toml:" "the manifest's line is named")
reckon_expect_contains("${out}" "does not exist" "the reason is given")
reckon_expect_contains("${out}" "Table 1" "the rest are still scored")
reckon_run(EXPECT_RC 3 ARGS batch ${TMP}/gone/study.toml --method dcdr --fixes-per-hour 12 --out ${TMP}/batch_gone
           OUT_VAR out)
reckon_expect_contains("${out}" "does not exist" "the batch reports it")
reckon_expect_file(${TMP}/batch_gone/d01-t1/dcdr/track.csv)

# A true path that shares no time with its deployment's sensor data (here a day later) scored every method against
# nothing while the tables still counted that individual: it is that deployment's reading failure, naming the file.
file(COPY ${DATA}/sample/ DESTINATION ${TMP}/late)
file(WRITE ${TMP}/late/d02/t2/truth.csv "time,lat_deg,lon_deg\n1800000000.0,51.5,-0.1\n1800000001.0,51.5,-0.1\n")
reckon_run(EXPECT_RC 3 ARGS compare ${TMP}/late/study.toml --out ${TMP}/out_late --fixes-per-hour 12 --no-figures
           --no-smoother OUT_VAR out)
reckon_expect_contains("${out}" "truth.csv: the true path" "the truth file is named")
reckon_expect_contains("${out}" "shares no time with the sensor data" "and why")
reckon_run(EXPECT_RC 2 ARGS run ${TMP}/late/d02/t2/deployment.toml --method gps --out ${TMP}/run_late OUT_VAR out)
reckon_expect_contains("${out}" "shares no time" "run refuses it too")
