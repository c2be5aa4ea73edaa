# cmake -DA=DIR -DB=DIR -DWHAT=TEXT -DTMP=SCRATCH -P same_outputs.cmake: fails unless A and B hold the same files,
# byte for byte, run records aside (reckon_expect_same_outputs of batch.cmake), for tests that are not CMake
# scripts themselves (tests/apps/lib/slurm_array.sh). TMP is a scratch folder that cli.cmake empties.
foreach(var A B WHAT TMP)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "same_outputs.cmake: -D${var}=... is required")
  endif()
endforeach()
include(${CMAKE_CURRENT_LIST_DIR}/batch.cmake)
reckon_expect_same_outputs("${A}" "${B}" "${WHAT}")
