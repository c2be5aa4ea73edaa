# Helpers for the `reckon batch` tests (tests/apps/batch_*.cmake).
include(${CMAKE_CURRENT_LIST_DIR}/cli.cmake)

# reckon_outputs(<dir> <var>): the files under dir, relative and sorted, run records (run.json, *.run.json) aside.
function(reckon_outputs dir var)
  file(GLOB_RECURSE files RELATIVE "${dir}" "${dir}/*")
  list(FILTER files EXCLUDE REGEX "(^|/)run\\.json$")
  list(FILTER files EXCLUDE REGEX "\\.run\\.json$")
  list(SORT files)
  set(${var} ${files} PARENT_SCOPE)
endfunction()

# reckon_expect_same_outputs(<dir_a> <dir_b> <what>): the same files, byte for byte, run records aside.
function(reckon_expect_same_outputs a b what)
  reckon_outputs("${a}" files_a)
  reckon_outputs("${b}" files_b)
  if(NOT files_a STREQUAL files_b)
    message(FATAL_ERROR "${what}: different files\n${a}: ${files_a}\n${b}: ${files_b}")
  endif()
  list(LENGTH files_a n)
  if(n EQUAL 0)
    message(FATAL_ERROR "${what}: no outputs in ${a}")
  endif()
  foreach(f ${files_a})
    file(SHA256 "${a}/${f}" ha)
    file(SHA256 "${b}/${f}" hb)
    if(NOT ha STREQUAL hb)
      message(FATAL_ERROR "${what}: ${f} differs between ${a} and ${b}")
    endif()
  endforeach()
endfunction()

# reckon_summary_rows(<summary.csv> <var>): its data rows (comments and the column names aside).
function(reckon_summary_rows path var)
  file(STRINGS "${path}" lines)
  list(FILTER lines EXCLUDE REGEX "^#")
  list(REMOVE_AT lines 0)
  set(${var} ${lines} PARENT_SCOPE)
endfunction()

# reckon_write_manifest(<path> <deployment paths...>): a study manifest listing the deployments in order.
function(reckon_write_manifest path)
  set(text "name = \"batch-test\"\n")
  foreach(d ${ARGN})
    string(APPEND text "[[deployment]]\npath = \"${d}\"\n")
  endforeach()
  file(WRITE "${path}" "${text}")
endfunction()
