# Bad input on the command line: each gets exit status 2 and a message naming the file and what to do.
include(${CMAKE_CURRENT_LIST_DIR}/lib/cli.cmake)
reckon_run(EXPECT_RC 2 ARGS epochs ${TMP}/no-such.toml --out ${TMP}/x.csv OUT_VAR out)
reckon_expect_contains("${out}" "no-such.toml" "missing file is named")

reckon_run(EXPECT_RC 2 ARGS epochs ${DATA}/fixtures/phyphox-walk-toulouse --accel-axes +y,+y,-z --out ${TMP}/x.csv
           OUT_VAR out)
reckon_expect_contains("${out}" "+y,+y,-z" "bad axis mapping is quoted")

file(WRITE ${TMP}/typo.toml "id = \"x\"\nepoch_seconds = 2\n[files]\ngps = \"gps.csv\"\n")
reckon_run(EXPECT_RC 2 ARGS epochs ${TMP}/typo.toml --out ${TMP}/x.csv OUT_VAR out)
reckon_expect_contains("${out}" "epoch_seconds" "unknown key is named")

reckon_run(EXPECT_RC 2 ARGS compare ${TMP}/nothing-here --out ${TMP}/cmp OUT_VAR out)
reckon_expect_contains("${out}" "nothing-here" "missing study is named")

reckon_run(EXPECT_RC 2 ARGS run ${DATA}/fixtures/furseal-trackreconstruction/deployment.toml --method kalman
           --out ${TMP}/run OUT_VAR out)
reckon_expect_contains("${out}" "kalman" "unknown method is named")
# An output folder that cannot be made (a file stands in its way) is a clear error, not an abort.
file(WRITE ${TMP}/blocker "not a folder")
reckon_run(EXPECT_RC 2 ARGS run ${DATA}/fixtures/furseal-trackreconstruction/deployment.toml --method dcdr
           --speed-model 1.5,0.5 --out ${TMP}/blocker/run OUT_VAR out)
reckon_expect_contains("${out}" "blocker" "the blocked output path is named")

# Two deployments with one id would overwrite each other's outputs.
set(seal ${DATA}/fixtures/furseal-trackreconstruction/deployment.toml)
file(WRITE ${TMP}/dup/study.toml "[[deployment]]\npath = \"${seal}\"\ntrial = \"a\"\n[[deployment]]\npath = \"${seal}\"\ntrial = \"b\"\n")
reckon_run(EXPECT_RC 2 ARGS compare ${TMP}/dup/study.toml --out ${TMP}/dup/out --speed-model 1.5,0.5 OUT_VAR out)
reckon_expect_contains("${out}" "two deployments have the id" "duplicate ids are refused")

# Malformed compare options are refused before any work, each naming the option.
set(sample ${DATA}/sample/study.toml)
reckon_run(EXPECT_RC 2 ARGS compare ${sample} --out ${TMP}/o1 --speed-model 6.2 OUT_VAR out)
reckon_expect_contains("${out}" "--speed-model" "a speed model without C")
reckon_run(EXPECT_RC 2 ARGS compare ${sample} --out ${TMP}/o2 --fixes-per-hour 12,0 OUT_VAR out)
reckon_expect_contains("${out}" "--fixes-per-hour: value 0 is outside" "a zero fix rate")
reckon_run(EXPECT_RC 2 ARGS compare ${sample} --out ${TMP}/o3 --fixes-per-hour 60 OUT_VAR out)
reckon_expect_contains("${out}" "--table-fixes-per-hour" "a table rate outside the sweep")
reckon_run(EXPECT_RC 2 ARGS compare ${sample} --out ${TMP}/o4 --tracks some OUT_VAR out)
reckon_expect_contains("${out}" "--tracks" "an unknown tracks choice")
reckon_run(EXPECT_RC 2 ARGS compare ${sample} --out ${TMP}/o5 --outlier-fraction 1.5 OUT_VAR out)
reckon_expect_contains("${out}" "--outlier-fraction" "an outlier fraction above 1")
reckon_run(EXPECT_RC 2 ARGS compare ${sample} --out ${TMP}/o6 --smoother-prior magic OUT_VAR out)
reckon_expect_contains("${out}" "--smoother-prior" "an unknown smoother prior")
reckon_run(EXPECT_RC 2 ARGS run ${DATA}/fixtures/furseal-trackreconstruction/deployment.toml --out ${TMP}/o7
           --smoother-prior magic OUT_VAR out)
reckon_expect_contains("${out}" "--smoother-prior" "an unknown smoother prior for run")
foreach(o o1 o2 o3 o4 o5 o6 o7)
  if(EXISTS ${TMP}/${o})
    message(FATAL_ERROR "a refused compare must not create its output folder (${o})")
  endif()
endforeach()

if(EXISTS ${TMP}/x.csv)
  message(FATAL_ERROR "a failed run must not leave an output file")
endif()
