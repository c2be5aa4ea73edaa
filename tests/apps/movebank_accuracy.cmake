# A Movebank export's accuracy attributes through the real binary (docs/formats.md, "Accuracy of a Movebank fix"):
# the sample trial's GPS rewritten as an e-obs export whose fixes carry eobs:horizontal-accuracy-estimate, gps:hdop
# and gps:satellite-count in turn. The counts reckon prints (kept, dropped above max_h_acc_m, without accuracy) are
# computed by tests/apps/lib/movebank_export.py from the precedence alone: the estimate, else HDOP x uere_m.
include(${CMAKE_CURRENT_LIST_DIR}/lib/cli.cmake)
reckon_copy_trial(${TMP}/t1)
find_program(PYTHON3 python3 REQUIRED)
execute_process(COMMAND ${PYTHON3} ${CMAKE_CURRENT_LIST_DIR}/lib/movebank_export.py accuracy ${TMP}/t1/gps.csv
                        ${TMP}/t1/export.csv
                RESULT_VARIABLE rc OUTPUT_VARIABLE expected)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "movebank_export.py accuracy failed: ${expected}")
endif()
list(GET expected 0 fixes_line)
list(GET expected 1 few)

string(CONCAT head "id = \"d01-t1-mb\"\nindividual = \"d01\"\n[files]\naccel = \"accel.csv\"\nmag = \"mag.csv\"\n"
         "mag_calibration = \"mag_cal.csv\"\n[accel]\nunits = \"g\"\naxes = [\"+y\", \"-x\", \"+z\"]\n"
         "[mag]\naxes = [\"-x\", \"-y\", \"+z\"]\ncalibration = \"recording\"\n[gps]\nfile = \"export.csv\"\n"
         "layout = \"movebank\"\n")
file(WRITE ${TMP}/t1/movebank.toml "${head}uere_m = 4.0\n")
reckon_run(EXPECT_RC 0 ARGS epochs ${TMP}/t1/movebank.toml --out ${TMP}/epochs.csv OUT_VAR out)
reckon_expect_contains("${out}" "GPS fixes          ${fixes_line}" "the precedence decides which fixes pass")
reckon_expect_contains("${out}" "without eobs:horizontal-accuracy-estimate took h_acc = gps:hdop x 4 m (uere_m)"
                       "the HDOP conversion is noted")
reckon_expect_contains("${out}"
                       "${few} fix(es) from fewer than 4 satellites (gps:satellite-count; 2-D fixes, poorer), ${few} kept"
                       "3-satellite fixes are counted and kept")

# min_satellites = 4 drops them, counted.
file(WRITE ${TMP}/t1/strict.toml "${head}uere_m = 4.0\nmin_satellites = 4\n")
reckon_run(EXPECT_RC 0 ARGS epochs ${TMP}/t1/strict.toml --out ${TMP}/strict.csv OUT_VAR strict)
reckon_expect_contains("${strict}" "dropped ${few} fix(es) from fewer than 4 satellites (min_satellites)"
                       "min_satellites drops the 2-D fixes")
string(FIND "${strict}" "without accuracy (kept)" pos)
if(NOT pos EQUAL -1)
  message(FATAL_ERROR "min_satellites = 4 should have dropped every fix without an accuracy (the 3-satellite "
                      "ones):\n${strict}")
endif()

# An HDOP that must become metres, without the receiver's range error: exit 2 at the first such fix (line 3, the
# second fix), saying which key to add; nothing is written.
file(WRITE ${TMP}/t1/no_uere.toml "${head}")
reckon_run(EXPECT_RC 2 ARGS epochs ${TMP}/t1/no_uere.toml --out ${TMP}/no_uere.csv OUT_VAR refused)
reckon_expect_contains("${refused}" "export.csv:3: the fix has gps:hdop 1.5 but no eobs:horizontal-accuracy-estimate"
                       "HDOP without UERE names the line")
reckon_expect_contains("${refused}" "add [gps] uere_m = " "and says what to do")
reckon_expect_absent(${TMP}/no_uere.csv "a refused read writes no epochs")
