# compare on a study without dense GPS (the real fur seal: 6 Fastloc fixes 20-40 min apart inside 2.3 h of sensor
# data; issue 11): it cannot score anything, and says why. It writes the tables it can (empty), summary.json with
# the reason, and its run record; lists only what it wrote; draws no figure (and says so); exits 3.
include(${CMAKE_CURRENT_LIST_DIR}/lib/cli.cmake)
set(toml ${DATA}/fixtures/furseal-trackreconstruction/deployment.toml)
foreach(variant figures no_figures)
  set(extra "")
  if(variant STREQUAL "no_figures")
    set(extra --no-figures)
  endif()
  reckon_run(EXPECT_RC 3 ARGS compare ${toml} --speed-model 1.5,0.5 --fixes-per-hour 60,12 --no-smoother ${extra}
             --out ${TMP}/${variant} OUT_VAR out)
  reckon_expect_contains("${out}" "no deployment of this study has dense GPS" "${variant}: the real cause is named")
  reckon_expect_contains("${out}" "furseal-2009-07-22: 276 fixes, median interval 18.4 min, 6 inside its sensor data"
                         "${variant}: the deployment's GPS is described")
  reckon_expect_contains("${out}" "--cross-validate" "${variant}: what to do instead is said")
  reckon_expect_contains("${out}" "wrote {table1.md,table1.csv,summary.json,sweep.csv,run.json}"
                         "${variant}: only what was written is listed")
  foreach(f table1.md table1.csv summary.json sweep.csv run.json)
    reckon_expect_file(${TMP}/${variant}/${f})
  endforeach()
  reckon_expect_absent(${TMP}/${variant}/tracks "${variant}: no track was scored")
  reckon_expect_absent(${TMP}/${variant}/figures "${variant}: no figure was drawn")
  file(READ ${TMP}/${variant}/summary.json summary)
  string(JSON reason GET "${summary}" nothing_scored)
  reckon_expect_contains("${reason}" "dense GPS" "${variant}: summary.json says why")
  string(JSON scored GET "${summary}" trials_scored)
  if(NOT scored EQUAL 0)
    message(FATAL_ERROR "${variant}: summary.json says ${scored} trials were scored")
  endif()
endforeach()
# With figures asked for, the note says none was drawn (not an error after the tables were written).
reckon_run(EXPECT_RC 3 ARGS compare ${toml} --speed-model 1.5,0.5 --fixes-per-hour 12 --no-smoother
           --out ${TMP}/again OUT_VAR out)
reckon_expect_contains("${out}" "figures: none drawn: nothing was scored" "the figures' absence is explained")
