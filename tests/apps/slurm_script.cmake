# scripts/slurm/reckon-batch.sbatch outside Slurm, with the variables a job array task would have: it runs the
# task's shard, and refuses a missing or inconsistent variable with exit status 2 and what to set. (On a real
# Slurm: tests/apps/lib/slurm_array.sh, the test cli.slurm_array.)
include(${CMAKE_CURRENT_LIST_DIR}/lib/batch.cmake)
get_filename_component(source ${DATA} DIRECTORY)
set(script ${source}/scripts/slurm/reckon-batch.sbatch)

# run_task(<rc> <out_var> <VAR=value...>): the script under `env -i` with only these variables (and PATH).
function(run_task expect_rc out_var)
  execute_process(COMMAND env -i PATH=$ENV{PATH} ${ARGN} bash ${script}
                  WORKING_DIRECTORY ${TMP} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
  if(NOT rc STREQUAL expect_rc)
    message(FATAL_ERROR "reckon-batch.sbatch with ${ARGN}: exit status ${rc}, expected ${expect_rc}\n${out}${err}")
  endif()
  set(${out_var} "${out}${err}" PARENT_SCOPE)
endfunction()

set(task SLURM_ARRAY_JOB_ID=7 SLURM_ARRAY_TASK_ID=1 SLURM_CPUS_PER_TASK=2 RECKON=${RECKON}
         RECKON_STUDY=${DATA}/sample/study.toml RECKON_OUT=${TMP}/out)
run_task(0 out ${task} RECKON_SHARDS=3 RECKON_METHODS=dcdr "RECKON_OPTIONS=--fixes-per-hour 12")
reckon_expect_contains("${out}" "--method dcdr --threads 2 --shard 1/3" "the task's shard, methods and threads")
reckon_expect_contains("${out}" "2 of 6 deployment(s) (shard 1/3)" "task 1 of 3 runs shard 1/3")
reckon_summary_rows(${TMP}/out/summary.shard-1-of-3.csv rows)
if(NOT rows MATCHES "^1,d01-t2,dcdr,ok,[^;]*;4,d03-t1,dcdr,ok,[^;]*$")
  message(FATAL_ERROR "shard 1/3 should hold deployments 1 and 4 with DCDR scored at 12 fixes/h: ${rows}")
endif()

# Each refusal names what to set, before reckon runs.
run_task(2 out RECKON_STUDY=s RECKON_OUT=o RECKON_SHARDS=3)
reckon_expect_contains("${out}" "not a task of a job array" "outside an array")
run_task(2 out SLURM_ARRAY_TASK_ID=0 RECKON_OUT=o RECKON_SHARDS=3)
reckon_expect_contains("${out}" "RECKON_STUDY is not set" "no study")
run_task(2 out SLURM_ARRAY_TASK_ID=0 RECKON_STUDY=s RECKON_SHARDS=3)
reckon_expect_contains("${out}" "RECKON_OUT is not set" "no output folder")
foreach(bad "" "0" "03" "three")
  run_task(2 out SLURM_ARRAY_TASK_ID=0 RECKON_STUDY=s RECKON_OUT=o "RECKON_SHARDS=${bad}")
  reckon_expect_contains("${out}" "RECKON_SHARDS='${bad}' is not a shard count" "shard count '${bad}'")
endforeach()
run_task(2 out SLURM_ARRAY_TASK_ID=3 RECKON_STUDY=s RECKON_OUT=o RECKON_SHARDS=3)
reckon_expect_contains("${out}" "use --array=0-2" "a task id beyond the shards")
reckon_expect_absent(${TMP}/o "a refused task")
