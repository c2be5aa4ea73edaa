# Magnetometer rows from a Movebank export through the real binary ([mag] layout = "movebank"; docs/formats.md,
# "Magnetometer rows"): the synthetic e-obs export of eobs_bursts.cmake with its magnetometer written in each of the
# export's two layouts, one sample per row (mag:magnetic-field-raw-x, -y, -z) and bursts beside the acceleration
# bursts (mag:magnetic-fields-raw interleaved in Z, X, Y order, mag:magnetic-field-axes, mag:magnetic-field-sampling-
# frequency-per-axis). The same field read from the export and from its own file must give the same epochs, byte for
# byte, in both; another animal's rows are left out; a bad value, a one-sample row among bursts, each malformed burst
# cell and a stray key stop with exit status 2 at their file and line.
include(${CMAKE_CURRENT_LIST_DIR}/lib/cli.cmake)
find_program(PYTHON3 python3 REQUIRED)

# Each layout in its own folder: its name, movebank_export.py's mode, the export it writes.
foreach(layout "rows;eobs-mag;export_mag.csv" "bursts;eobs-magbursts;export_magb.csv")
  list(GET layout 0 dir)
  list(GET layout 1 mode)
  list(GET layout 2 csv)
  set(d ${TMP}/${dir})
  execute_process(COMMAND ${PYTHON3} ${CMAKE_CURRENT_LIST_DIR}/lib/movebank_export.py ${mode} ${d}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE expected)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "movebank_export.py ${mode} failed: ${expected}")
  endif()
  set(accel "[accel]\nfile = \"${csv}\"\nlayout = \"movebank\"\nzero_count = 2048\nslope_g_per_count = 0.001\n")
  set(gps "[gps]\nfile = \"${csv}\"\nlayout = \"movebank\"\n")
  file(WRITE ${d}/own_file.toml "id = \"anna\"\nindividual = \"Anna\"\n${accel}[mag]\nfile = \"mag.csv\"\n"
                                "calibration = \"none\"\n${gps}")
  file(WRITE ${d}/export.toml "id = \"anna\"\nindividual = \"Anna\"\n${accel}[mag]\nfile = \"${csv}\"\n"
                              "layout = \"movebank\"\ncalibration = \"none\"\n${gps}")
  reckon_run(EXPECT_RC 0 ARGS epochs ${d}/own_file.toml --out ${d}/own_file.csv)
  # (Not --out export.csv: that is the generator's export, which reckon will not overwrite.)
  reckon_run(EXPECT_RC 0 ARGS epochs ${d}/export.toml --out ${d}/export_epochs.csv OUT_VAR out_${dir})
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${d}/own_file.csv ${d}/export_epochs.csv
                  RESULT_VARIABLE differ)
  if(NOT differ EQUAL 0)
    message(FATAL_ERROR "the export's magnetometer ${dir} gave other epochs than the same field in its own file")
  endif()
  file(READ ${d}/export_epochs.csv.run.json record)
  string(JSON epochs GET "${record}" results prepare epochs)
  if(NOT epochs EQUAL 120)
    message(FATAL_ERROR "${dir}: run record: ${epochs} epochs, expected 120 (30 bursts of 4 complete 2 s windows)")
  endif()
endforeach()
reckon_expect_contains("${out_rows}" "export_mag.csv: left out 62 row(s) of other animals or sensors"
                       "the magnetometer read keeps Anna's 18000 magnetometer rows only (not 30 bursts, 30 fixes and Bert's two rows)")
reckon_expect_contains("${out_bursts}" "export_magb.csv (mag): 30 magnetometer burst(s) of 80 samples per axis at 10 Hz, 2400 samples"
                       "the burst read says what it found")
reckon_expect_contains("${out_bursts}" "export_magb.csv (mag): 62 row(s) of other animals or sensors left out"
                       "Anna's magnetometer bursts only (not her 30 acceleration bursts and 30 fixes, nor Bert's rows)")

# One sample per row: a value out of range on Anna's first magnetometer row (line 3).
file(READ ${TMP}/rows/export_mag.csv text)
reckon_replace_first("${text}" "magnetometer,Anna,,,,,30.0,5.0,40.0" "magnetometer,Anna,,,,,3e9,5.0,40.0" spoiled)
reckon_epochs_refuse(${TMP}/range export_mag.csv "${spoiled}" ${TMP}/rows/export.toml 3
                     "column 'mag:magnetic-field-raw-x': value 3e+09 is outside")
# A burst among Anna's one-sample rows (on line 3, with the burst attributes as last columns): her rows are then
# read as bursts, and her next one-sample row (line 4) stops the read, since an animal's rows are read in one layout.
string(REPLACE "\n" ",,,\n" mixed "${text}")
reckon_replace_first("${mixed}" "mag:magnetic-field-raw-z,,,\n"
                     "mag:magnetic-field-raw-z,mag:magnetic-field-axes,mag:magnetic-field-sampling-frequency-per-axis,mag:magnetic-fields-raw\n"
                     mixed)
reckon_replace_first("${mixed}" "magnetometer,Anna,,,,,30.0,5.0,40.0,,,\n"
                     "magnetometer,Anna,,,,,,,,XYZ,10,30 5 40 30 5 40\n" mixed)
reckon_epochs_refuse(${TMP}/mixed export_mag.csv "${mixed}" ${TMP}/rows/export.toml 4
                     "this magnetometer row holds one sample (mag:magnetic-field-raw-x")
reckon_expect_contains("${REFUSED}" "reckon reads an animal's rows in one layout" "and says why")

# Bursts: malformed cells, each on Anna's first magnetometer burst (line 3), with the way out.
file(READ ${TMP}/bursts/export_magb.csv text)
# Each case: its name, the text whose first occurrence (on line 3) is spoiled, what it becomes, the message.
reckon_epochs_refuse_each("${text}" export_magb.csv ${TMP}/bursts/export.toml 3 "list its line in [mag] skip_lines"
  "token;,ZXY,10,40.0 30.0;,ZXY,10,40.0 3O.0;value 2, '3O.0', is not a number"
  "count;,ZXY,10,40.0 30.0 5.0 ;,ZXY,10,30.0 5.0 ;holds 239 values, not a multiple of the 3 axes 'ZXY'"
  "axes;,ZXY,10,;,ZZY,10,;mag:magnetic-field-axes 'ZZY': reckon needs the three axes X, Y and Z once each"
  "frequency;,ZXY,10,;,ZXY,,;mag:magnetic-field-sampling-frequency-per-axis is missing")

set(accel "[accel]\nfile = \"export_mag.csv\"\nlayout = \"movebank\"\nzero_count = 2048\nslope_g_per_count = 0.001\n")
set(gps "[gps]\nfile = \"export_mag.csv\"\nlayout = \"movebank\"\n")
file(WRITE ${TMP}/rows/key.toml "id = \"anna\"\nindividual = \"Anna\"\n${accel}[mag]\nfile = \"export_mag.csv\"\n"
                                "layout = \"movebank\"\ncolumns = [\"a\", \"b\", \"c\"]\n${gps}")
reckon_run(EXPECT_RC 2 ARGS epochs ${TMP}/rows/key.toml --out ${TMP}/rows/k.csv OUT_VAR stray)
reckon_expect_contains("${stray}" "key.toml:11: unknown key 'columns'" "a declared-column key is refused at its line")
