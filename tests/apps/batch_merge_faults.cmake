# batch --merge killed midway (issue 13): a merge that dies while copying leaves every method folder of its --out with
# the previous complete set (or the new one, for those it finished), never a mix of the two merges' files; the next
# merge removes what the killed one left and completes with a single merge's outputs. The kill comes from the
# kernel at a known point: under a file-size limit (prlimit --fsize) one byte below the smallest run.json, larger
# here than the tracks (one-minute deployments), the copy of the first run.json gets SIGXFSZ. A merge that copied
# file by file, run.json last, was killed there with the new track beside the old record: this test failed on it.
include(${CMAKE_CURRENT_LIST_DIR}/lib/batch.cmake)
find_program(PRLIMIT prlimit REQUIRED)  # util-linux, in every Debian
file(REMOVE_RECURSE ${TMP})
reckon_run(EXPECT_RC 0 ARGS simulate --out ${TMP}/study --seed 2 --study --individuals 1 --min-trials 2 --max-trials 2
           --minutes 1)
set(common ${TMP}/study --method gps --threads 1)
# Two batches of two shards each; other fix schedules give other bytes in every output.
foreach(k 0 1)
  reckon_run(EXPECT_RC 0 ARGS batch ${common} --fixes-per-hour 720 --shard ${k}/2 --out ${TMP}/a${k})
  reckon_run(EXPECT_RC 0 ARGS batch ${common} --fixes-per-hour 360 --shard ${k}/2 --out ${TMP}/b${k})
endforeach()
reckon_run(EXPECT_RC 0 ARGS batch --merge ${TMP}/b0 ${TMP}/b1 --out ${TMP}/ref_b)
reckon_run(EXPECT_RC 0 ARGS batch --merge ${TMP}/a0 ${TMP}/a1 --out ${TMP}/merged)
file(COPY ${TMP}/merged/ DESTINATION ${TMP}/ref_a)

# folder_digest(<dir> <var>): "file=sha256" of every file under dir, sorted; temporaries aside (killed runs leave
# them, and they are never outputs).
function(folder_digest dir var)
  file(GLOB_RECURSE files RELATIVE "${dir}" "${dir}/*")
  list(FILTER files EXCLUDE REGEX "\\.(tmp|old)\\.")
  list(SORT files)
  set(digest "")
  foreach(f ${files})
    file(SHA256 "${dir}/${f}" h)
    list(APPEND digest "${f}=${h}")
  endforeach()
  set(${var} "${digest}" PARENT_SCOPE)
endfunction()

# The size limit: one byte below the smallest run.json that the merge copies, above every other file.
file(GLOB_RECURSE copied ${TMP}/b0/* ${TMP}/b1/*)
list(FILTER copied INCLUDE REGEX "/b[01]/[^/]+/[^/]+/[^/]+$")  # the files of the method folders
set(records ${copied})
list(FILTER records INCLUDE REGEX "/run\\.json$")
list(FILTER copied EXCLUDE REGEX "/run\\.json$")
set(limit 1000000000)
foreach(f ${records})
  file(SIZE ${f} size)
  if(size LESS_EQUAL limit)
    math(EXPR limit "${size} - 1")
  endif()
endforeach()
foreach(f ${copied})
  file(SIZE ${f} size)
  if(NOT size LESS limit)
    message(FATAL_ERROR "${f} (${size} bytes) is not smaller than every run.json: the kill would come before them")
  endif()
endforeach()
execute_process(COMMAND ${PRLIMIT} --fsize=${limit} ${RECKON} batch --merge ${TMP}/b0 ${TMP}/b1 --out ${TMP}/merged
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out TIMEOUT 120)
if(rc EQUAL 0)
  message(FATAL_ERROR "the merge under a ${limit}-byte file limit was not stopped:\n${out}")
endif()
message(STATUS "merge under a ${limit}-byte file limit: ${rc}")

# Each method folder: the previous merge's set or the new one, whole.
file(GLOB folders RELATIVE ${TMP}/ref_a ${TMP}/ref_a/*/*)
list(FILTER folders INCLUDE REGEX "/")
set(previous 0)
foreach(d ${folders})
  folder_digest(${TMP}/merged/${d} now)
  folder_digest(${TMP}/ref_a/${d} a)
  folder_digest(${TMP}/ref_b/${d} b)
  if(now STREQUAL a)
    math(EXPR previous "${previous} + 1")
  elseif(NOT now STREQUAL b)
    message(FATAL_ERROR "${d} after the killed merge is neither the previous set nor the new one:\n${now}\n"
                        "previous: ${a}\nnew: ${b}")
  endif()
endforeach()
if(previous EQUAL 0)
  message(FATAL_ERROR "the merge was not stopped midway: every method folder is new")
endif()
file(SHA256 ${TMP}/merged/summary.csv summary_now)
file(SHA256 ${TMP}/ref_a/summary.csv summary_a)
if(NOT summary_now STREQUAL summary_a)
  message(FATAL_ERROR "the killed merge replaced summary.csv")
endif()

# The next merge cleans up after the killed one and equals a merge into a new folder.
reckon_run(EXPECT_RC 0 ARGS batch --merge ${TMP}/b0 ${TMP}/b1 --out ${TMP}/merged)
file(GLOB_RECURSE left LIST_DIRECTORIES true ${TMP}/merged/*)
list(FILTER left INCLUDE REGEX "\\.(tmp|old)\\.")
if(left)
  message(FATAL_ERROR "the merge after a killed one left temporaries: ${left}")
endif()
reckon_expect_same_outputs(${TMP}/ref_b ${TMP}/merged "a merge over a killed one")
