# A rerun of `reckon batch` skips what is up to date (outputs complete, same options, same input checksums) and
# redoes the rest: a changed input, a lost output, a run killed before its record, or other options.
include(${CMAKE_CURRENT_LIST_DIR}/lib/batch.cmake)
set(s ${DATA}/sample)
# Copies, so that the test can change an input.
foreach(d d01/t1 d02/t1 d03/t2)
  file(COPY ${s}/${d}/ DESTINATION ${TMP}/data/${d})
endforeach()
reckon_write_manifest(${TMP}/study.toml ${TMP}/data/d01/t1/deployment.toml ${TMP}/data/d02/t1/deployment.toml
                      ${TMP}/data/d03/t2/deployment.toml)
set(common ${TMP}/study.toml --method dcdr --fixes-per-hour 12 --threads 2 --out ${TMP}/out)
reckon_run(EXPECT_RC 0 ARGS batch ${common} OUT_VAR first)
reckon_expect_contains("${first}" "3 ok (0 up to date" "the first run does everything")
file(COPY ${TMP}/out/ DESTINATION ${TMP}/first)

# Nothing changed: everything skipped, the same summary.
reckon_run(EXPECT_RC 0 ARGS batch ${common} OUT_VAR second)
reckon_expect_contains("${second}" "3 ok (3 up to date" "an unchanged rerun skips everything")
reckon_expect_same_outputs(${TMP}/first ${TMP}/out "a skipping rerun")
file(READ ${TMP}/out/d01-t1/dcdr/run.json record_after)
file(READ ${TMP}/first/d01-t1/dcdr/run.json record_before)
if(NOT record_after STREQUAL record_before)
  message(FATAL_ERROR "a skipped deployment's run record was rewritten")
endif()

# One input changed (a GPS line dropped), one output lost, one run "killed" before its record: all three redone.
file(STRINGS ${TMP}/data/d01/t1/gps.csv gps)
list(REMOVE_AT gps -1)
list(JOIN gps "\n" gps)
file(WRITE ${TMP}/data/d01/t1/gps.csv "${gps}\n")
file(REMOVE ${TMP}/out/d02-t1/dcdr/track.csv)
file(REMOVE ${TMP}/out/d03-t2/dcdr/run.json)
file(WRITE ${TMP}/out/d03-t2/dcdr/track.csv.tmp.99999 "half a track, from a killed run")
reckon_run(EXPECT_RC 0 ARGS batch ${common} OUT_VAR third)
reckon_expect_contains("${third}" "3 ok (0 up to date" "changed input, lost output and missing record are redone")
reckon_expect_file(${TMP}/out/d02-t1/dcdr/track.csv)
reckon_expect_file(${TMP}/out/d03-t2/dcdr/run.json)  # also: no temporary file left beside it

# Only one changed since: one redone.
file(STRINGS ${TMP}/data/d02/t1/gps.csv gps2)
list(REMOVE_AT gps2 -1)
list(JOIN gps2 "\n" gps2)
file(WRITE ${TMP}/data/d02/t1/gps.csv "${gps2}\n")
reckon_run(EXPECT_RC 0 ARGS batch ${common} OUT_VAR fourth)
reckon_expect_contains("${fourth}" "3 ok (2 up to date" "only the deployment whose input changed is redone")

# Other options: redone; --no-resume: redone.
reckon_run(EXPECT_RC 0 ARGS batch ${TMP}/study.toml --method dcdr --fixes-per-hour 6 --out ${TMP}/out
           OUT_VAR fifth)
reckon_expect_contains("${fifth}" "3 ok (0 up to date" "other options redo everything")
reckon_run(EXPECT_RC 0 ARGS batch ${TMP}/study.toml --method dcdr --fixes-per-hour 6 --out ${TMP}/out
           --no-resume OUT_VAR sixth)
reckon_expect_contains("${sixth}" "3 ok (0 up to date" "--no-resume redoes everything")

# A record written by another reckon version (an upgrade may change any output): that run is redone, the others
# skipped.
set(six ${TMP}/study.toml --method dcdr --fixes-per-hour 6 --out ${TMP}/out)
file(READ ${TMP}/out/d02-t1/dcdr/run.json record)
string(JSON version GET "${record}" reckon_version)
string(JSON record SET "${record}" reckon_version "\"0.0.0-older\"")
file(WRITE ${TMP}/out/d02-t1/dcdr/run.json "${record}")
reckon_run(EXPECT_RC 0 ARGS batch ${six} OUT_VAR seventh)
reckon_expect_contains("${seventh}" "3 ok (2 up to date" "a record of another reckon version is redone")
file(READ ${TMP}/out/d02-t1/dcdr/run.json record)
string(JSON redone GET "${record}" reckon_version)
if(NOT redone STREQUAL version)
  message(FATAL_ERROR "the redone run records version ${redone}, expected ${version}")
endif()

# The manifest names an individual for a deployment: its outputs carry that label (as compare takes it), and a rerun
# after the manifest changed it redoes that deployment alone.
file(READ ${TMP}/study.toml manifest)
string(REPLACE "path = \"${TMP}/data/d01/t1/deployment.toml\""
               "path = \"${TMP}/data/d01/t1/deployment.toml\"\nindividual = \"renamed\"" renamed "${manifest}")
file(WRITE ${TMP}/study.toml "${renamed}")
set(labelled ${TMP}/study.toml --method dcdr --fixes-per-hour 6 --format csv,movebank --out ${TMP}/labels)
reckon_run(EXPECT_RC 0 ARGS batch ${labelled})
file(READ ${TMP}/labels/d01-t1/dcdr/track_movebank.csv movebank)
if(NOT movebank MATCHES ",renamed,")
  message(FATAL_ERROR "the manifest's individual is not the track's label:\n${movebank}")
endif()
string(REPLACE "individual = \"renamed\"" "individual = \"again\"" again "${renamed}")
file(WRITE ${TMP}/study.toml "${again}")
reckon_run(EXPECT_RC 0 ARGS batch ${labelled} OUT_VAR relabelled)
reckon_expect_contains("${relabelled}" "3 ok (2 up to date" "a changed label redoes that deployment")
file(WRITE ${TMP}/study.toml "${manifest}")

# A rerun started from another folder (a cluster job's) finds every deployment up to date: the records keep
# absolute paths.
file(MAKE_DIRECTORY ${TMP}/elsewhere)
execute_process(COMMAND ${RECKON} batch ../study.toml --method dcdr --fixes-per-hour 6 --out ../out
                WORKING_DIRECTORY ${TMP}/elsewhere RESULT_VARIABLE rc OUTPUT_VARIABLE moved ERROR_VARIABLE moved_err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "batch from another folder: exit status ${rc}\n${moved}${moved_err}")
endif()
reckon_expect_contains("${moved}" "3 ok (3 up to date" "a rerun from another folder skips everything")
