# Magnetometer rows from a Movebank export through the real binary ([mag] layout = "movebank"; docs/formats.md,
# "Magnetometer rows"): the synthetic e-obs export of eobs_bursts.cmake with its magnetometer written as the
# export's magnetometer rows (mag:magnetic-field-raw-x, -y, -z), one sample per row. The same field read from the
# export and from its own file must give the same epochs, byte for byte; another animal's rows are left out; a bad
# value, a burst cell and a stray key stop with exit status 2 at their file and line.
include(${CMAKE_CURRENT_LIST_DIR}/lib/cli.cmake)
find_program(PYTHON3 python3 REQUIRED)
execute_process(COMMAND ${PYTHON3} ${CMAKE_CURRENT_LIST_DIR}/lib/movebank_export.py eobs-mag ${TMP}
                RESULT_VARIABLE rc OUTPUT_VARIABLE expected)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "movebank_export.py eobs-mag failed: ${expected}")
endif()

set(accel "[accel]\nfile = \"export_mag.csv\"\nlayout = \"movebank\"\nzero_count = 2048\nslope_g_per_count = 0.001\n")
set(gps "[gps]\nfile = \"export_mag.csv\"\nlayout = \"movebank\"\n")
file(WRITE ${TMP}/own_file.toml "id = \"anna\"\nindividual = \"Anna\"\n${accel}[mag]\nfile = \"mag.csv\"\n"
                                "calibration = \"none\"\n${gps}")
file(WRITE ${TMP}/export.toml "id = \"anna\"\nindividual = \"Anna\"\n${accel}[mag]\nfile = \"export_mag.csv\"\n"
                              "layout = \"movebank\"\ncalibration = \"none\"\n${gps}")
reckon_run(EXPECT_RC 0 ARGS epochs ${TMP}/own_file.toml --out ${TMP}/own_file.csv)
reckon_run(EXPECT_RC 0 ARGS epochs ${TMP}/export.toml --out ${TMP}/export.csv OUT_VAR out)
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${TMP}/own_file.csv ${TMP}/export.csv RESULT_VARIABLE differ)
if(NOT differ EQUAL 0)
  message(FATAL_ERROR "the export's magnetometer rows gave other epochs than the same field in its own file")
endif()
reckon_expect_contains("${out}" "export_mag.csv: left out 62 row(s) of other animals or sensors"
                       "the magnetometer read keeps Anna's 18000 magnetometer rows only (not 30 bursts, 30 fixes and Bert's two rows)")
file(READ ${TMP}/export.csv.run.json record)
string(JSON epochs GET "${record}" results prepare epochs)
if(NOT epochs EQUAL 120)
  message(FATAL_ERROR "run record: ${epochs} epochs, expected 120 (30 bursts of 4 complete 2 s windows)")
endif()

# A value out of range on Anna's first magnetometer row (line 3), a burst cell there, and a declared-column key.
file(READ ${TMP}/export_mag.csv text)
string(FIND "${text}" "magnetometer,Anna,,,,,30.0,5.0,40.0" at)
string(SUBSTRING "${text}" 0 ${at} before)
string(SUBSTRING "${text}" ${at} -1 rest)
string(LENGTH "magnetometer,Anna,,,,,30.0,5.0,40.0" n)
string(SUBSTRING "${rest}" ${n} -1 after)
foreach(case "range;magnetometer,Anna,,,,,3e9,5.0,40.0;column 'mag:magnetic-field-raw-x': value 3e+09 is outside"
             "burst;magnetometer,Anna,,,,,,,;this magnetometer row holds magnetometer bursts")
  list(GET case 0 name)
  list(GET case 1 row)
  list(GET case 2 message)
  file(MAKE_DIRECTORY ${TMP}/${name})
  set(spoiled "${before}${row}${after}")
  if(name STREQUAL "burst")  # The burst attribute as a last column, empty but on that row.
    string(REPLACE "\n" ",\n" spoiled "${spoiled}")
    string(REPLACE "mag:magnetic-field-raw-z,\n" "mag:magnetic-field-raw-z,mag:magnetic-fields-raw\n" spoiled
           "${spoiled}")
    string(REPLACE "${row},\n" "${row},30 5 40 30 5 40\n" spoiled "${spoiled}")
  endif()
  file(WRITE ${TMP}/${name}/export_mag.csv "${spoiled}")
  file(COPY ${TMP}/export.toml DESTINATION ${TMP}/${name})
  reckon_run(EXPECT_RC 2 ARGS epochs ${TMP}/${name}/export.toml --out ${TMP}/${name}/e.csv OUT_VAR bad)
  reckon_expect_contains("${bad}" "${name}/export_mag.csv:3: " "${name}: the message names the file and line")
  reckon_expect_contains("${bad}" "${message}" "${name}: the message says what is wrong")
endforeach()
file(WRITE ${TMP}/key.toml "id = \"anna\"\nindividual = \"Anna\"\n${accel}[mag]\nfile = \"export_mag.csv\"\n"
                           "layout = \"movebank\"\ncolumns = [\"a\", \"b\", \"c\"]\n${gps}")
reckon_run(EXPECT_RC 2 ARGS epochs ${TMP}/key.toml --out ${TMP}/k.csv OUT_VAR stray)
reckon_expect_contains("${stray}" "key.toml:11: unknown key 'columns'" "a declared-column key is refused at its line")
