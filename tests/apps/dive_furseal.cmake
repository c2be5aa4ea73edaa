# The fur seal with its depth gauge through the real binary (docs/formats.md, "Depth of a diving animal"):
# deployment-depth.toml declares rawdata.csv's Depth column, deployment.toml does not. With one speed model, DR
# with the depth must be shorter than DR taken level by exactly the projection of every epoch's speed on the
# horizontal (tests/apps/lib/check_dive.py sums it from the epochs), the depth must be printed and recorded, and
# the level deployment's summary and record must say nothing of depth.
include(${CMAKE_CURRENT_LIST_DIR}/lib/cli.cmake)
find_program(PYTHON3 python3 REQUIRED)
set(seal ${DATA}/fixtures/furseal-trackreconstruction)
set(model --speed-model 1.5,0.5)
reckon_run(EXPECT_RC 0 ARGS epochs ${seal}/deployment-depth.toml --out ${TMP}/epochs.csv OUT_VAR epochs_out)
reckon_expect_contains("${epochs_out}" "depth              8319 samples from column 'Depth' (2.0 to 9.5 m); rate over 6.0 s"
                       "the depth line names the samples, their range and the window")
file(STRINGS ${TMP}/epochs.csv header LIMIT_COUNT 1)
reckon_expect_contains("${header}" ",gps_speed_mps,depth_rate_mps" "the epochs carry their depth rate")

reckon_run(EXPECT_RC 0 ARGS run ${seal}/deployment-depth.toml --method dr ${model} --no-figure --out ${TMP}/depth
           OUT_VAR depth_out)
reckon_run(EXPECT_RC 0 ARGS run ${seal}/deployment.toml --method dr ${model} --no-figure --out ${TMP}/level
           OUT_VAR level_out)
reckon_expect_contains("${depth_out}" "speed projected on the horizontal" "run prints the depth line")
string(FIND "${level_out}" "  depth  " at)
if(NOT at EQUAL -1)
  message(FATAL_ERROR "a deployment without a depth column prints a depth line:\n${level_out}")
endif()
file(READ ${TMP}/depth/run.json record)
string(JSON with_rate GET "${record}" results prepare depth epochs_with_rate)
string(JSON samples GET "${record}" results prepare depth samples)
if(NOT samples EQUAL 8319 OR with_rate LESS 4000)
  message(FATAL_ERROR "run record: ${samples} depth samples (expected 8319), ${with_rate} epochs with a rate")
endif()
file(READ ${TMP}/level/run.json level_record)
string(JSON none ERROR_VARIABLE absent GET "${level_record}" results prepare depth)
if(NOT absent)
  message(FATAL_ERROR "the level deployment's record has a depth entry: ${none}")
endif()

execute_process(COMMAND ${PYTHON3} ${CMAKE_CURRENT_LIST_DIR}/lib/check_dive.py ${TMP}/epochs.csv
                        ${TMP}/depth/track.csv ${TMP}/level/track.csv 1.5 0.5
                RESULT_VARIABLE rc OUTPUT_VARIABLE lengths)
message(STATUS "fur seal DR: ${lengths}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "DR with the depth is not the level DR projected on the horizontal: ${lengths}")
endif()
