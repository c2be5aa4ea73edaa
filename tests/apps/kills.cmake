# Fault injection (issue 13): `compare` and `batch` killed (SIGKILL, SIGTERM) at moments drawn from a seeded
# generator over a run's measured duration; after each kill every output folder holds the previous complete set or
# a complete new one, and a final rerun completes with a clean run's outputs (tests/apps/lib/kill_runs.py; its
# first line prints the seed).
include(${CMAKE_CURRENT_LIST_DIR}/lib/cli.cmake)
find_program(PYTHON3 python3 REQUIRED)
execute_process(COMMAND ${PYTHON3} ${CMAKE_CURRENT_LIST_DIR}/lib/kill_runs.py ${RECKON} ${DATA} ${TMP}/kills 8 16
                RESULT_VARIABLE rc TIMEOUT 300)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "kill_runs.py: ${rc}")
endif()
