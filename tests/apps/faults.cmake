# Faults and concurrent runs (issue 13): two runs into one --out cannot both write it; a rerun leaves none of the
# previous run's files; a run killed at any moment leaves the previous complete outputs, and the next run removes
# its temporaries and completes; a full disk leaves the previous outputs or nothing.
set(small_disk ${TMP}/small-disk)
execute_process(COMMAND umount ${small_disk} OUTPUT_QUIET ERROR_QUIET)  # Left mounted by an interrupted run.
include(${CMAKE_CURRENT_LIST_DIR}/lib/cli.cmake)
set(study ${DATA}/sample)
set(trial ${DATA}/sample/d01/t1/deployment.toml)

# listing(<folder> <var>): the folder's files, relative, sorted.
function(listing folder var)
  file(GLOB_RECURSE files RELATIVE ${folder} ${folder}/*)
  list(SORT files)
  set(${var} "${files}" PARENT_SCOPE)
endfunction()
# seed_of(<folder> <var>): the seed its run.json records.
function(seed_of folder var)
  file(READ ${folder}/run.json record)
  string(JSON seed GET "${record}" seed)
  set(${var} ${seed} PARENT_SCOPE)
endfunction()
# expect_set(<folder> <what>): exactly the files of a complete run with the seed its run.json records (the seed
# picks the training trials, so which tracks exist).
function(expect_set folder what)
  seed_of(${folder} seed)
  listing(${folder} files)
  if(NOT files STREQUAL reference_${seed})
    message(FATAL_ERROR "${what}: ${folder} is not a complete set:\n${files}\nexpected:\n${reference_${seed}}")
  endif()
endfunction()
# expect_complete(<folder> <what>): expect_set, and no temporary left beside it.
function(expect_complete folder what)
  expect_set(${folder} "${what}")
  file(GLOB temps ${folder}.tmp.* ${folder}.old.*)
  if(temps)
    message(FATAL_ERROR "${what}: temporaries left beside ${folder}: ${temps}")
  endif()
endfunction()

set(fast --no-figures --fixes-per-hour 12 --threads 1)
foreach(seed 1 2 3)
  reckon_run(EXPECT_RC 0 ARGS compare ${study} --out ${TMP}/ref${seed} ${fast} --seed ${seed})
  listing(${TMP}/ref${seed} reference_${seed})
endforeach()
file(RENAME ${TMP}/ref1 ${TMP}/ref)

# Two runs at once into one folder: one runs, the other stops at the lock; the folder is the winner's alone.
# Both start together from one shell; each one's status and messages go to its own file.
set(launch [=[R=$1; D=$2; shift 2
("$R" "$@" --seed 1 > "$D/a.txt" 2>&1; echo $? > "$D/a.rc") &
("$R" "$@" --seed 2 > "$D/b.txt" 2>&1; echo $? > "$D/b.rc") &
wait]=])
execute_process(COMMAND sh -c "${launch}" sh ${RECKON} ${TMP} compare ${study} --out ${TMP}/both ${fast} TIMEOUT 120)
file(STRINGS ${TMP}/a.rc rc_a)
file(STRINGS ${TMP}/b.rc rc_b)
file(READ ${TMP}/a.txt out_a)
file(READ ${TMP}/b.txt out_b)
set(rcs ${rc_a} ${rc_b})
list(SORT rcs)
if(NOT rcs STREQUAL "0;2")
  message(FATAL_ERROR "two concurrent runs: exit statuses ${rcs}, expected one 0 and one 2\n${out_a}\n${out_b}")
endif()
set(err "${out_a}${out_b}")
reckon_expect_contains("${err}" "another reckon run" "the second run names the lock")
expect_complete(${TMP}/both "after two concurrent runs")

# A rerun replaces the folder as a whole: tracks of a deployment the new study lacks do not survive.
file(COPY ${study}/ DESTINATION ${TMP}/two)
file(WRITE ${TMP}/two/study.toml "[[deployment]]\npath = \"d01/t1/deployment.toml\"\n[[deployment]]\npath = \"d01/t2/deployment.toml\"\n")
reckon_run(EXPECT_RC 0 ARGS compare ${TMP}/two --out ${TMP}/rerun ${fast} --speed-model 4.6,0.25)
reckon_run(EXPECT_RC 0 ARGS compare ${study} --out ${TMP}/rerun ${fast} --seed 1)
expect_complete(${TMP}/rerun "a rerun over a study of other deployments")
# Figures of a run with figures do not survive a rerun with --no-figures.
reckon_run(EXPECT_RC 0 ARGS compare ${study} --out ${TMP}/figures --fixes-per-hour 12 --threads 1 --seed 1)
if(NOT IS_DIRECTORY ${TMP}/figures/figures)
  message(FATAL_ERROR "the run with figures wrote no figures/ folder")
endif()
reckon_run(EXPECT_RC 0 ARGS compare ${study} --out ${TMP}/figures ${fast} --seed 1)
expect_complete(${TMP}/figures "a --no-figures rerun over a run with figures")
reckon_run(EXPECT_RC 0 ARGS run ${trial} --method smoother --out ${TMP}/run-rerun)
# Without its figure, so that the smoother run's figure/ must not survive either.
reckon_run(EXPECT_RC 0 ARGS run ${trial} --method gps --no-figure --out ${TMP}/run-rerun)
listing(${TMP}/run-rerun files)
if(NOT files STREQUAL "run.json;track.csv")
  message(FATAL_ERROR "a gps rerun (no figure) over a smoother run left: ${files}")
endif()

# Killed at a spread of moments (the same each time: a fixed seed), compare leaves the previous complete set or a
# complete new one; the next run removes the killed run's temporaries and completes.
string(RANDOM LENGTH 16 ALPHABET 0123456789 RANDOM_SEED 13 digits)
foreach(k RANGE 0 7)
  math(EXPR at "2 * ${k}")
  string(SUBSTRING "${digits}" ${at} 2 pair)
  string(SUBSTRING "${pair}" 0 1 first)
  string(SUBSTRING "${pair}" 1 1 tenths)
  math(EXPR whole "${first} % 2")
  set(delay "${whole}.${tenths}5")  # 0.05-1.95 s: reading, scoring and writing all get hit.
  execute_process(COMMAND timeout -s KILL ${delay} ${RECKON} compare ${study} --out ${TMP}/ref ${fast} --seed 2
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  expect_set(${TMP}/ref "killed after ${delay} s (status ${rc})")
  file(GLOB temps ${TMP}/ref.tmp.*)
  message(STATUS "compare stopped after ${delay} s: status ${rc}, temporaries left: ${temps}")
endforeach()
# One killed run certainly leaves its staging folder; the next run lists its removal and completes.
file(MAKE_DIRECTORY ${TMP}/ref.tmp.999999)
file(WRITE ${TMP}/ref.tmp.999999/table1.md "half")
reckon_run(EXPECT_RC 0 ARGS compare ${study} --out ${TMP}/ref ${fast} --seed 3 OUT_VAR out)
reckon_expect_contains("${out}" "removed ${TMP}/ref.tmp.999999, left by a killed run" "the cleanup is listed")
expect_complete(${TMP}/ref "the run after the killed ones")
seed_of(${TMP}/ref seed)
if(NOT seed EQUAL 3)
  message(FATAL_ERROR "the run after the killed ones did not put its outputs in place (seed ${seed})")
endif()
# A single-file output (epochs): a killed run's temporaries are removed by the next run into that file.
execute_process(COMMAND timeout -s KILL 0.05 ${RECKON} epochs ${trial} --out ${TMP}/e.csv OUTPUT_QUIET ERROR_QUIET)
file(WRITE ${TMP}/e.csv.tmp.999999 "half")
file(WRITE ${TMP}/e.csv.run.json.tmp.999998 "half")
reckon_run(EXPECT_RC 0 ARGS epochs ${trial} --out ${TMP}/e.csv OUT_VAR out)
reckon_expect_contains("${out}" "removed ${TMP}/e.csv.tmp.999999" "the epochs cleanup is listed")
reckon_expect_file(${TMP}/e.csv)
reckon_expect_file(${TMP}/e.csv.run.json)

# A full disk (a 300 kB file system, where one can be mounted): the failed run is exit status 2 naming the disk
# space, and the previous complete outputs stay; a first run leaves nothing.
file(MAKE_DIRECTORY ${small_disk})
execute_process(COMMAND mount -t tmpfs -o size=300k tmpfs ${small_disk} RESULT_VARIABLE mounted OUTPUT_QUIET ERROR_QUIET)
if(NOT mounted EQUAL 0)
  message(STATUS "no tmpfs can be mounted here (not root?): the full-disk cases are skipped")
  return()
endif()
execute_process(COMMAND ${RECKON} compare ${study} --out ${small_disk}/c ${fast} --seed 1 --tracks none
                RESULT_VARIABLE rc1 OUTPUT_QUIET ERROR_QUIET)
listing(${small_disk}/c small_reference)
file(SHA256 ${small_disk}/c/run.json record_before)
execute_process(COMMAND ${RECKON} compare ${study} --out ${small_disk}/c ${fast} --seed 2
                RESULT_VARIABLE rc2 OUTPUT_VARIABLE out2 ERROR_VARIABLE err2)
listing(${small_disk}/c after_full)
file(SHA256 ${small_disk}/c/run.json record_after)
execute_process(COMMAND ${RECKON} run ${trial} --method smoother --out ${small_disk}/r
                RESULT_VARIABLE rc3 OUTPUT_QUIET ERROR_VARIABLE err3)
file(GLOB leftovers ${small_disk}/r ${small_disk}/*.tmp.*)
execute_process(COMMAND umount ${small_disk})
if(NOT rc1 EQUAL 0)
  message(FATAL_ERROR "the small compare should fit in 300 kB (status ${rc1})")
endif()
if(NOT rc2 EQUAL 2 OR NOT err2 MATCHES "check free disk space")
  message(FATAL_ERROR "compare on a full disk: status ${rc2}, expected 2 naming the disk space
${err2}")
endif()
if(NOT after_full STREQUAL small_reference OR NOT record_before STREQUAL record_after)
  message(FATAL_ERROR "the failed run changed the previous outputs:
${after_full}
was
${small_reference}")
endif()
if(NOT rc3 EQUAL 2 OR leftovers)
  message(FATAL_ERROR "run on a full disk: status ${rc3}, left ${leftovers}
${err3}")
endif()
