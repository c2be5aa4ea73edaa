# e-obs burst accelerations from a Movebank export through the real binary (docs/formats.md, "e-obs bursts"): a
# synthetic tag (tests/apps/lib/movebank_export.py) records 8 s at 10 Hz every minute; its raw counts are chosen so
# that every complete 2 s window has VeDBA sqrt(0.1² + 0.05²) g by hand. The epochs must have exactly that, the
# summary must state the duty cycle the script computes and warn that the stream is mostly gaps, and malformed
# cells must stop with exit status 2 at their file and line.
include(${CMAKE_CURRENT_LIST_DIR}/lib/cli.cmake)
find_program(PYTHON3 python3 REQUIRED)
set(lib ${CMAKE_CURRENT_LIST_DIR}/lib/movebank_export.py)
execute_process(COMMAND ${PYTHON3} ${lib} eobs ${TMP} RESULT_VARIABLE rc OUTPUT_VARIABLE expected)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "movebank_export.py eobs failed: ${expected}")
endif()
list(GET expected 0 vedba)
list(GET expected 1 epochs)
list(GET expected 2 recording)

set(accel "[accel]\nfile = \"export.csv\"\nlayout = \"movebank\"\n")
set(rest "[mag]\nfile = \"mag.csv\"\ncalibration = \"none\"\n[gps]\nfile = \"export.csv\"\nlayout = \"movebank\"\n")
file(WRITE ${TMP}/anna.toml "id = \"anna\"\nindividual = \"Anna\"\n${accel}zero_count = 2048\n"
                            "slope_g_per_count = [0.001, 0.001, 0.001]\n${rest}")
reckon_run(EXPECT_RC 0 ARGS epochs ${TMP}/anna.toml --out ${TMP}/epochs.csv OUT_VAR out)
reckon_expect_contains("${out}" "30 e-obs burst(s) of 80 samples per axis at 10 Hz, 2400 samples" "the bursts are read")
reckon_expect_contains("${out}" "recording          ${recording}" "the duty cycle is stated")
reckon_expect_contains("${out}" "warning: " "a stream that is mostly gaps is a warning")
reckon_expect_contains("${out}" "export.csv (accel): 31 row(s) of other animals or sensors left out"
                       "the GPS rows and Bert's burst are not Anna's bursts")
execute_process(COMMAND ${PYTHON3} ${lib} check-vedba ${TMP}/epochs.csv ${vedba} ${epochs}
                RESULT_VARIABLE rc OUTPUT_VARIABLE why)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the epochs' VeDBA is not the hand-computed ${vedba} g: ${why}")
endif()
file(READ ${TMP}/epochs.csv.run.json record)
string(JSON bursts GET "${record}" results prepare accel_recording bursts)
if(NOT bursts EQUAL 30)
  message(FATAL_ERROR "run record: ${bursts} accelerometer bursts, expected 30")
endif()

# A method runs on the bursts as on any duty-cycled accelerometer: DCDR with a given speed model, one fix a minute.
reckon_run(EXPECT_RC 0 ARGS run ${TMP}/anna.toml --method dcdr --speed-model 1.5,0.5 --no-figure --out ${TMP}/run
           OUT_VAR ran)
reckon_expect_contains("${ran}" "method             dcdr with 30 fixes" "DCDR corrects with the export's fixes")
reckon_expect_file(${TMP}/run/track.csv)

# The tag's calibration has no default: without it, exit 2 saying where a user finds it.
file(WRITE ${TMP}/uncalibrated.toml "id = \"anna\"\nindividual = \"Anna\"\n${accel}slope_g_per_count = 0.001\n${rest}")
reckon_run(EXPECT_RC 2 ARGS epochs ${TMP}/uncalibrated.toml --out ${TMP}/u.csv OUT_VAR refused)
reckon_expect_contains("${refused}" "uncalibrated.toml:5: [accel] layout = \"movebank\" reads e-obs raw counts"
                       "a missing zero point names the description's line")
reckon_expect_contains("${refused}" "add [accel] zero_count = ... (one number, or [X, Y, Z]) from e-obs's documentation"
                       "and says where to find it")

# Malformed cells, each on the first burst's row (line 2 of export.csv): exit 2 with file, line and the way out.
file(READ ${TMP}/export.csv text)
# Each case: its name, the text whose first occurrence (on line 2) is spoiled, what it becomes, the message.
set(REFUSE_BESIDE ${TMP}/mag.csv)
reckon_epochs_refuse_each("${text}" export.csv ${TMP}/anna.toml 2 "list its line in [accel] skip_lines"
  "token;,10,2148 2098 1048;,10,2148 2098 1O48;value 3, '1O48', is not a whole count"
  "count;1948 1998 1048\n;1948 1998\n;holds 239 counts, not a multiple of the 3 axes 'XYZ'"
  "frequency;,XYZ,10,;,XYZ,,;eobs:acceleration-sampling-frequency-per-axis is missing")
unset(REFUSE_BESIDE)
