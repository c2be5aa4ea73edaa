# A study run as 3 shards (as a Slurm job array would) and merged equals the single-process batch byte for byte
# (run records aside), whether the shards write into one folder or each into its own.
include(${CMAKE_CURRENT_LIST_DIR}/lib/batch.cmake)
set(study ${DATA}/sample/study.toml)
set(common ${study} --method dcdr --fixes-per-hour 12 --threads 1)
reckon_run(EXPECT_RC 0 ARGS batch ${common} --out ${TMP}/single)
foreach(k 0 1 2)
  reckon_run(EXPECT_RC 0 ARGS batch ${common} --shard ${k}/3 --out ${TMP}/shared OUT_VAR out)
  reckon_expect_contains("${out}" "2 of 6 deployment(s) (shard ${k}/3)" "shard ${k} takes every third deployment")
  reckon_run(EXPECT_RC 0 ARGS batch ${common} --shard ${k}/3 --out ${TMP}/own${k})
endforeach()
reckon_summary_rows(${TMP}/own1/summary.shard-1-of-3.csv rows)
if(NOT rows MATCHES "^1,d01-t2,dcdr,ok,.*;4,d03-t1,dcdr,ok,")
  message(FATAL_ERROR "shard 1/3 should hold deployments 1 and 4: ${rows}")
endif()

# Merging refuses an incomplete set of shards, naming the missing one.
reckon_run(EXPECT_RC 2 ARGS batch --merge ${TMP}/own0 ${TMP}/own2 --out ${TMP}/partial OUT_VAR out)
reckon_expect_contains("${out}" "shard 1/3 is missing" "a missing shard is named")

# All shards into one folder, merged in place.
reckon_run(EXPECT_RC 0 ARGS batch --merge ${TMP}/shared --out ${TMP}/shared)
file(GLOB shard_files ${TMP}/shared/summary.shard-* ${TMP}/shared/batch.shard-*)
file(REMOVE ${shard_files})
reckon_expect_same_outputs(${TMP}/single ${TMP}/shared "3 shards in one folder, merged")

# Each shard in its own folder, merged into a new one.
reckon_run(EXPECT_RC 0 ARGS batch --merge ${TMP}/own0 ${TMP}/own1 ${TMP}/own2 --out ${TMP}/merged OUT_VAR out)
reckon_expect_contains("${out}" "6 ok" "the merged table has every deployment")
reckon_expect_same_outputs(${TMP}/single ${TMP}/merged "3 shards in their own folders, merged")

# A shard summary named for an impossible shard (N = 0, or K >= N) is refused by name, not divided by.
foreach(bad "0-of-0" "3-of-3")
  file(MAKE_DIRECTORY ${TMP}/bad_${bad})
  file(COPY ${TMP}/own0/ DESTINATION ${TMP}/bad_${bad})
  file(GLOB shard_files ${TMP}/bad_${bad}/summary.shard-*.csv)
  list(GET shard_files 0 one)
  file(RENAME ${one} ${TMP}/bad_${bad}/summary.shard-${bad}.csv)
  reckon_run(EXPECT_RC 2 ARGS batch --merge ${TMP}/bad_${bad} --out ${TMP}/merged_${bad} OUT_VAR out)
  reckon_expect_contains("${out}" "is impossible (need 0 <= K < N)" "shard ${bad} is refused")
endforeach()

# A shard's method folder removed or changed after the shard ran: the merge reports that deployment as failed (exit
# 3) instead of listing it ok with no track or with another one, and still merges the rest.
file(COPY ${TMP}/own0/ DESTINATION ${TMP}/gone0)
file(REMOVE_RECURSE ${TMP}/gone0/d01-t1/dcdr)
file(COPY ${TMP}/own1/ DESTINATION ${TMP}/changed1)
file(APPEND ${TMP}/changed1/d01-t2/dcdr/track.csv "junk\n")
reckon_run(EXPECT_RC 3 ARGS batch --merge ${TMP}/gone0 ${TMP}/changed1 ${TMP}/own2 --out ${TMP}/merged_bad OUT_VAR out)
reckon_summary_rows(${TMP}/merged_bad/summary.csv rows)
if(NOT rows MATCHES "^0,d01-t1,dcdr,failed,.*no run.json.*;1,d01-t2,dcdr,failed,.*track.csv is not the file")
  message(FATAL_ERROR "the merge should fail the removed and the changed folder: ${rows}")
endif()
if(EXISTS ${TMP}/merged_bad/d01-t2/dcdr/track.csv)
  message(FATAL_ERROR "the merge copied a track that is not the one its run.json lists")
endif()
reckon_expect_file(${TMP}/merged_bad/d03-t1/dcdr/track.csv)
