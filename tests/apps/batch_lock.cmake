# A batch owns its --out as `run` and `compare` do (core/io/output_folder.h): while another run holds the folder's
# lock a batch stops with exit status 2 naming that process, before writing anything; the shards of one job array
# share the folder and each holds its own shard's lock; a merge needs the folder alone. The lock is held here by
# util-linux's flock(1) on the lock file reckon uses (.NAME.lock beside the folder), with a process id in it as
# reckon writes its own.
include(${CMAKE_CURRENT_LIST_DIR}/lib/batch.cmake)
find_program(FLOCK flock REQUIRED)
set(s ${DATA}/sample)
reckon_write_manifest(${TMP}/study.toml ${s}/d01/t1/deployment.toml ${s}/d02/t1/deployment.toml)
set(common ${TMP}/study.toml --method dcdr --fixes-per-hour 12)

# hold(<lock file> <flock option> <reckon args...>): runs reckon while flock(1) holds the lock (-x or -s);
# sets rc and out.
macro(hold lock mode)
  file(WRITE ${lock} "4242")
  execute_process(COMMAND ${FLOCK} ${mode} ${lock} ${RECKON} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err TIMEOUT 120)
  string(APPEND out "${err}")
endmacro()
# A second reckon under flock's hold: `flock LOCK reckon ...` runs reckon with the lock held by flock itself, so
# reckon's own attempt conflicts exactly as a second run's would.
hold(${TMP}/.busy.lock -x batch ${common} --out ${TMP}/busy)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "a batch into a locked --out: exit status ${rc}, expected 2\n${out}")
endif()
reckon_expect_contains("${out}" "another reckon run (process 4242) is writing this output" "the holder is named")
reckon_expect_absent(${TMP}/busy "a refused batch")

# A shared hold (another shard of the same folder) lets a shard run, not an unsharded batch.
hold(${TMP}/.shared.lock -s batch ${common} --shard 0/2 --out ${TMP}/shared)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "a shard beside another shard: exit status ${rc}, expected 0\n${out}")
endif()
reckon_expect_file(${TMP}/shared/summary.shard-0-of-2.csv)
hold(${TMP}/.shared.lock -s batch ${common} --out ${TMP}/shared)
if(NOT rc EQUAL 2 OR NOT out MATCHES "another reckon run")
  message(FATAL_ERROR "an unsharded batch beside a running shard: exit status ${rc}, expected 2\n${out}")
endif()
# The same shard twice: the second stops.
hold(${TMP}/.shared.shard-1-of-2.lock -x batch ${common} --shard 1/2 --out ${TMP}/shared)
if(NOT rc EQUAL 2 OR NOT out MATCHES "another reckon run \\(process 4242\\)")
  message(FATAL_ERROR "a second copy of shard 1/2: exit status ${rc}, expected 2\n${out}")
endif()
reckon_expect_absent(${TMP}/shared/summary.shard-1-of-2.csv "the refused shard's summary")
# The merge waits for no shard: while one holds the folder it is refused.
reckon_run(EXPECT_RC 0 ARGS batch ${common} --shard 1/2 --out ${TMP}/shared)
hold(${TMP}/.shared.lock -s batch --merge ${TMP}/shared --out ${TMP}/shared)
if(NOT rc EQUAL 2 OR NOT out MATCHES "another reckon run")
  message(FATAL_ERROR "a merge while a shard runs: exit status ${rc}, expected 2\n${out}")
endif()
reckon_run(EXPECT_RC 0 ARGS batch --merge ${TMP}/shared --out ${TMP}/shared)
reckon_expect_file(${TMP}/shared/summary.csv)

# A killed batch's temporaries of the summary and record are removed by the next batch into the folder.
reckon_run(EXPECT_RC 0 ARGS batch ${common} --out ${TMP}/killed)
file(WRITE ${TMP}/killed/summary.csv.tmp.999999 "half a summary")
file(WRITE ${TMP}/killed/batch.run.json.tmp.999998 "half a record")
file(MAKE_DIRECTORY ${TMP}/killed/d01-t1/dcdr.tmp.999997)
reckon_run(EXPECT_RC 0 ARGS batch ${common} --out ${TMP}/killed)
file(GLOB_RECURSE left ${TMP}/killed/*.tmp.*)
file(GLOB staged LIST_DIRECTORIES true ${TMP}/killed/d01-t1/*.tmp.*)
if(left OR staged)
  message(FATAL_ERROR "a batch left a killed batch's temporaries: ${left} ${staged}")
endif()
