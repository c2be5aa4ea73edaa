# Helpers for the command-line tests: each tests/apps/*.cmake script runs the real `reckon` binary (-DRECKON=...)
# and checks its exit status, its output and the files it writes. -DDATA, -DSHARED and -DTMP are set by CTest.

# reckon_run(EXPECT_RC <rc> ARGS <args...> [OUT_VAR <var>]): runs reckon, fails unless the exit status matches;
# stdout and stderr together go to OUT_VAR. Every run is stopped after 120 s, so that a hang fails the test (its
# status is then "Process terminated due to timeout").
function(reckon_run)
  cmake_parse_arguments(R "" "EXPECT_RC;OUT_VAR" "ARGS" ${ARGN})
  execute_process(COMMAND ${RECKON} ${R_ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                  TIMEOUT 120)
  if(NOT rc STREQUAL R_EXPECT_RC)
    message(FATAL_ERROR "reckon ${R_ARGS}: exit status ${rc}, expected ${R_EXPECT_RC}\nstdout:\n${out}\nstderr:\n${err}")
  endif()
  if(R_OUT_VAR)
    set(${R_OUT_VAR} "${out}${err}" PARENT_SCOPE)
  endif()
endfunction()

# reckon_expect_contains(<text> <substring> <what>)
function(reckon_expect_contains text substring what)
  string(FIND "${text}" "${substring}" pos)
  if(pos EQUAL -1)
    message(FATAL_ERROR "${what}: expected to find '${substring}' in:\n${text}")
  endif()
endfunction()

# reckon_expect_file(<path>): the file exists and is not empty; no temporary file is left beside it.
function(reckon_expect_file path)
  if(NOT EXISTS "${path}")
    message(FATAL_ERROR "expected output file ${path}")
  endif()
  file(SIZE "${path}" size)
  if(size EQUAL 0)
    message(FATAL_ERROR "output file ${path} is empty")
  endif()
  get_filename_component(dir "${path}" DIRECTORY)
  file(GLOB temps "${dir}/*.tmp.*")
  if(temps)
    message(FATAL_ERROR "temporary files left behind: ${temps}")
  endif()
endfunction()

# reckon_copy_trial(<dir>): a fresh copy of the sample study's first trial (data/sample/d01/t1) in <dir>, to spoil.
function(reckon_copy_trial dir)
  file(REMOVE_RECURSE "${dir}")
  file(COPY "${DATA}/sample/d01/t1/" DESTINATION "${dir}")
endfunction()

# reckon_edit_line(<file> <line> <regex> <replacement>): replaces <regex> in 1-based line <line> of <file>; line 0
# means the last line.
function(reckon_edit_line path line regex replacement)
  file(STRINGS "${path}" lines)
  list(LENGTH lines n)
  if(line EQUAL 0)
    math(EXPR index "${n} - 1")
  else()
    math(EXPR index "${line} - 1")
  endif()
  list(GET lines ${index} text)
  string(REGEX REPLACE "${regex}" "${replacement}" edited "${text}")
  if(edited STREQUAL text)
    message(FATAL_ERROR "reckon_edit_line: '${regex}' does not match line ${line} of ${path}: ${text}")
  endif()
  list(REMOVE_AT lines ${index})
  list(INSERT lines ${index} "${edited}")
  list(JOIN lines "\n" joined)
  file(WRITE "${path}" "${joined}\n")
endfunction()

# reckon_expect_absent(<path> <what>): nothing exists at <path>.
function(reckon_expect_absent path what)
  if(EXISTS "${path}" OR IS_SYMLINK "${path}")
    message(FATAL_ERROR "${what}: ${path} should not exist")
  endif()
endfunction()

# reckon_count_lines(<path> <var>): number of lines in a file.
function(reckon_count_lines path var)
  file(STRINGS "${path}" lines)
  list(LENGTH lines n)
  set(${var} ${n} PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${TMP}")
file(MAKE_DIRECTORY "${TMP}")

# reckon_replace_first(<text> <from> <to> <out_var>): <text> with its first <from> replaced by <to>, into <out_var>;
# fails where <text> holds no <from>.
function(reckon_replace_first text from to out_var)
  string(FIND "${text}" "${from}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "reckon_replace_first: '${from}' is not in the text")
  endif()
  string(SUBSTRING "${text}" 0 ${at} before)
  string(LENGTH "${from}" n)
  math(EXPR after_at "${at} + ${n}")
  string(SUBSTRING "${text}" ${after_at} -1 after)
  set(${out_var} "${before}${to}${after}" PARENT_SCOPE)
endfunction()

# reckon_epochs_refuse(<dir> <file> <text> <toml> <line> <message>): writes <text> as <dir>/<file> beside a copy of
# the description <toml>, runs `reckon epochs` on the copy and expects exit status 2 with "<dir's name>/<file>:<line>: "
# (the file and line) and <message> (what is wrong) in what it printed, which is left in REFUSED.
function(reckon_epochs_refuse dir file text toml line message)
  get_filename_component(leaf "${dir}" NAME)
  get_filename_component(name "${toml}" NAME)
  file(MAKE_DIRECTORY "${dir}")
  file(WRITE "${dir}/${file}" "${text}")
  file(COPY "${toml}" DESTINATION "${dir}")
  reckon_run(EXPECT_RC 2 ARGS epochs ${dir}/${name} --out ${dir}/e.csv OUT_VAR bad)
  reckon_expect_contains("${bad}" "${leaf}/${file}:${line}: " "${leaf}: the message names the file and line")
  reckon_expect_contains("${bad}" "${message}" "${leaf}: the message says what is wrong")
  set(REFUSED "${bad}" PARENT_SCOPE)
endfunction()

# reckon_epochs_refuse_each(<text> <file> <toml> <line> <hint> <case>...): for each case "<name>;<from>;<to>;<message>",
# <text> with its first <from> made <to> goes through reckon_epochs_refuse in ${TMP}/<name> (beside copies of the
# files listed in REFUSE_BESIDE, if any), which must also say <hint> (what to do).
function(reckon_epochs_refuse_each text file toml line hint)
  math(EXPR last "${ARGC} - 1")
  foreach(i RANGE 5 ${last})
    set(case "${ARGV${i}}")
    list(GET case 0 name)
    list(GET case 1 from)
    list(GET case 2 to)
    list(GET case 3 message)
    reckon_replace_first("${text}" "${from}" "${to}" spoiled)
    if(REFUSE_BESIDE)
      file(COPY ${REFUSE_BESIDE} DESTINATION ${TMP}/${name})
    endif()
    reckon_epochs_refuse(${TMP}/${name} ${file} "${spoiled}" ${toml} ${line} "${message}")
    reckon_expect_contains("${REFUSED}" "${hint}" "${name}: and what to do")
  endforeach()
endfunction()
