# Impossible values and far-off time stamps (issue 13): each stops with exit status 2 at its file and line, or is
# a documented handling counted in the summary; none runs out of memory, hangs, or gives a silent wrong answer.
include(${CMAKE_CURRENT_LIST_DIR}/lib/cli.cmake)

# spoil(<name> <file> <line> <regex> <replacement> <expected rc> <expected text>): one row of one file of a fresh
# copy of the sample trial is edited; `epochs` must exit with the status and print the text.
function(spoil name file line regex replacement rc expected)
  reckon_copy_trial(${TMP}/${name})
  reckon_edit_line(${TMP}/${name}/${file} ${line} "${regex}" "${replacement}")
  reckon_run(EXPECT_RC ${rc} ARGS epochs ${TMP}/${name}/deployment.toml --out ${TMP}/${name}.csv OUT_VAR out)
  reckon_expect_contains("${out}" "${expected}" "${name}")
  set(out "${out}" PARENT_SCOPE)
endfunction()

set(range "outside the valid range")
# Far-off stamps: beyond 2099 is a corrupt field, named with its line (1e20 used to hang, 2100 to exhaust memory).
spoil(year2100 accel.csv 0 "^[0-9.]+" "4102444800" 2 "accel.csv:82951: time '4102444800' is outside 1970-01-01")
spoil(stamp1e20 accel.csv 0 "^[0-9.]+" "1e20" 2 "accel.csv:82951: time '1e20' is outside")
# One last row in 2099 is a gap, counted, and no epoch spans it: the summary shows it and memory stays small.
spoil(year2099 accel.csv 0 "^[0-9.]+" "4102000000" 0 "wrote 829 epochs")
reckon_expect_contains("${out}" "1 gap(s) longer than 5 s" "a far last stamp is a counted gap")
# An unset GPS clock (2000-01-01) on the first fix: the fix lies outside the sensor data and is not used.
spoil(clock2000 gps.csv 2 "^[0-9.]+" "946684800" 0 "wrote 829 epochs")
# With one fewer fix inside the sensor data than the unspoiled trial has.
foreach(case clean clock2000)
  reckon_copy_trial(${TMP}/${case})
  if(case STREQUAL "clock2000")
    reckon_edit_line(${TMP}/${case}/gps.csv 2 "^[0-9.]+" "946684800")
  endif()
  reckon_run(EXPECT_RC 0 ARGS run ${TMP}/${case}/deployment.toml --method gps --out ${TMP}/${case}-run OUT_VAR out)
  string(REGEX MATCH "fixes in window +([0-9]+) of 8295" found "${out}")
  if(NOT found)
    message(FATAL_ERROR "${case}: no 'fixes in window N of 8295' line:\n${out}")
  endif()
  set(inside_${case} ${CMAKE_MATCH_1})
endforeach()
# A regular schedule over the 23 years from the stray fix to the trial is drawn per sample, not per slot.
reckon_run(EXPECT_RC 0 ARGS run ${TMP}/clock2000/deployment.toml --method gps --fixes-per-hour 3600
           --out ${TMP}/clock2000-schedule OUT_VAR out)
reckon_expect_contains("${out}" "vs 1 Hz GPS" "a schedule across the stray fix's gap is scored")
math(EXPR expected "${inside_clean} - 1")
if(NOT inside_clock2000 EQUAL expected)
  message(FATAL_ERROR "the fix stamped 2000 should be counted outside: ${inside_clock2000} vs ${inside_clean}")
endif()

# Values no sensor gives, each at its line.
spoil(accel30digits accel.csv 5 ",[^,]+$" ",123456789012345678901234567890" 2 "accel.csv:5: column 'z': value 1.23457e+29 is ${range} [-500, 500] g")
spoil(negspeed gps.csv 5 "^([^,]+,[^,]+,[^,]+,[^,]+),[^,]+," "\\1,-1.5," 2 "gps.csv:5: column 'speed_mps': value -1.5 is ${range}")
spoil(neghacc gps.csv 5 "^([^,]+,[^,]+,[^,]+),[^,]+," "\\1,-2," 2 "gps.csv:5: column 'h_acc_m': value -2 is ${range}")
spoil(lat91 gps.csv 6 "^([^,]+),[^,]+," "\\1,91," 2 "gps.csv:6: column 'lat_deg': value 91 is ${range} [-90, 90] degrees; are the latitude")
spoil(truthlat91 truth.csv 5 "^([^,]+),[^,]+," "\\1,91," 2 "truth.csv:5: latitude 91")
spoil(mag1e308 mag.csv 7 ",[^,]+$" ",1e308" 2 "mag.csv:7: column 'z': value 1e+308 is ${range}")

# Streams that read zero throughout: a sensor that was not recording.
foreach(stream accel mag)
  reckon_copy_trial(${TMP}/zero-${stream})
  file(STRINGS ${TMP}/zero-${stream}/${stream}.csv rows)
  list(POP_FRONT rows header)
  list(TRANSFORM rows REPLACE ",.*$" ",0,0,0")
  list(JOIN rows "\n" body)
  file(WRITE ${TMP}/zero-${stream}/${stream}.csv "${header}\n${body}\n")
  reckon_run(EXPECT_RC 2 ARGS epochs ${TMP}/zero-${stream}/deployment.toml --out ${TMP}/zero.csv OUT_VAR out)
  reckon_expect_contains("${out}" "${stream}.csv: at least half the rows read 0 on every axis" "all-zero ${stream}")
endforeach()

# On-collar epochs (a simulated long deployment) with an impossible VeDBA and a negative one.
reckon_run(EXPECT_RC 0 ARGS simulate --long-days 0.1 --seed 3 --out ${TMP}/long)
foreach(vedba 1.2e29 -0.5)
  file(COPY ${TMP}/long/ DESTINATION ${TMP}/long-${vedba})
  reckon_edit_line(${TMP}/long-${vedba}/epochs.csv 3 "^([^,]+),[^,]+," "\\1,${vedba},")
  reckon_run(EXPECT_RC 2 ARGS epochs ${TMP}/long-${vedba}/deployment.toml --out ${TMP}/long-${vedba}.csv OUT_VAR out)
  reckon_expect_contains("${out}" "epochs.csv:3: column 'vedba_g'" "VeDBA ${vedba} in epochs.csv")
endforeach()

# Messages: Excel's byte order mark is no part of the first column's name; a binary or huge header is not echoed.
reckon_copy_trial(${TMP}/bom)
file(READ ${TMP}/bom/gps.csv gps_text)
string(ASCII 239 187 191 bom)
file(WRITE ${TMP}/bom/gps.csv "${bom}${gps_text}")
reckon_run(EXPECT_RC 0 ARGS epochs ${TMP}/bom/deployment.toml --out ${TMP}/bom.csv OUT_VAR out)
reckon_expect_contains("${out}" "kept 8295" "a UTF-8 BOM before the header")
reckon_copy_trial(${TMP}/huge)
string(REPEAT "x" 200000 long_name)
file(WRITE ${TMP}/huge/gps.csv "${long_name},lat_deg\n1,2\n")
reckon_run(EXPECT_RC 2 ARGS epochs ${TMP}/huge/deployment.toml --out ${TMP}/huge.csv OUT_VAR out)
string(LENGTH "${out}" length)
if(length GREATER 2000)
  message(FATAL_ERROR "a 200 kB header name was echoed (${length} bytes of message)")
endif()
reckon_expect_contains("${out}" "no column 'time'" "the huge header's missing column is named")
# A huge time field is quoted short too.
reckon_copy_trial(${TMP}/huge-time)
reckon_edit_line(${TMP}/huge-time/accel.csv 3 "^[0-9.]+" "${long_name}")
reckon_run(EXPECT_RC 2 ARGS epochs ${TMP}/huge-time/deployment.toml --out ${TMP}/huge.csv OUT_VAR out)
string(LENGTH "${out}" length)
if(length GREATER 2000)
  message(FATAL_ERROR "a 200 kB time field was echoed (${length} bytes of message)")
endif()
reckon_expect_contains("${out}" "accel.csv:3: cannot read time 'xxxxxxxx" "the huge time field's line is named")
# A description pointing at a file that is not CSV at all does not print that file's first line.
reckon_copy_trial(${TMP}/foreign)
file(WRITE ${TMP}/foreign/secret.txt "root:x:0:0:root:/root:/bin/bash\nline two\n")
file(READ ${TMP}/foreign/deployment.toml description)
string(REPLACE "gps = \"gps.csv\"" "gps = \"secret.txt\"" description "${description}")
file(WRITE ${TMP}/foreign/deployment.toml "${description}")
reckon_run(EXPECT_RC 2 ARGS epochs ${TMP}/foreign/deployment.toml --out ${TMP}/foreign.csv OUT_VAR out)
reckon_expect_contains("${out}" "not a CSV file" "a foreign file is called what it is")
string(FIND "${out}" "root:x" leaked)
if(NOT leaked EQUAL -1)
  message(FATAL_ERROR "the foreign file's first line was printed:\n${out}")
endif()

# A phyphox export whose second START precedes the first: the clock was set back, so absolute times would run
# backwards.
file(COPY ${DATA}/fixtures/phyphox-walk-toulouse/ DESTINATION ${TMP}/phyphox)
file(MAKE_DIRECTORY ${TMP}/phyphox/meta)
file(WRITE ${TMP}/phyphox/meta/time.csv "\"event\",\"experiment time\",\"system time\",\"system time text\"\n"
     "\"START\",0.0,1700000100.0,\"x\"\n\"PAUSE\",5.0,1700000105.0,\"x\"\n\"START\",5.0,1700000000.0,\"x\"\n")
reckon_run(EXPECT_RC 2 ARGS epochs ${TMP}/phyphox --accel-axes +y,+x,-z --max-h-acc-m 50 --out ${TMP}/phyphox.csv
           OUT_VAR out)
reckon_expect_contains("${out}" "time.csv:4: this START's system time is earlier" "a START going back in time")

# An epoch length that would make the window count astronomical is refused as an option and as a key.
reckon_copy_trial(${TMP}/tiny-epoch)
reckon_run(EXPECT_RC 2 ARGS epochs ${TMP}/tiny-epoch/deployment.toml --epoch-s 1e-9 --out ${TMP}/tiny.csv OUT_VAR out)
reckon_expect_contains("${out}" "--epoch-s: value 1e-09 is ${range} [0.01, 3600] s" "--epoch-s 1e-9")
file(READ ${TMP}/tiny-epoch/deployment.toml description)
string(REPLACE "epoch_s = 2.0" "epoch_s = 1e9" description "${description}")
file(WRITE ${TMP}/tiny-epoch/deployment.toml "${description}")
reckon_run(EXPECT_RC 2 ARGS epochs ${TMP}/tiny-epoch/deployment.toml --out ${TMP}/tiny.csv OUT_VAR out)
reckon_expect_contains("${out}" "deployment.toml:6: epoch_s: value 1e+09 is ${range}" "epoch_s = 1e9 in the TOML")
# A magnetometer whose stamps jitter past gap_s gives no epoch: the message says why, not "time zones".
reckon_copy_trial(${TMP}/jitter)
# Pairs of rows a millisecond apart once a second: the median interval says 1 kHz, and no window has a thousandth
# of the rows that rate promises.
set(rows "time,x,y,z\n")
foreach(k RANGE 0 1650)
  math(EXPR t "1700038800 + ${k}")
  string(APPEND rows "${t}.000,340,-127,217\n${t}.001,322,-141,231\n")
endforeach()
file(WRITE ${TMP}/jitter/mag.csv "${rows}")
reckon_run(EXPECT_RC 2 ARGS epochs ${TMP}/jitter/deployment.toml --out ${TMP}/jitter.csv OUT_VAR out)
reckon_expect_contains("${out}" "no complete epoch of 2 s" "zero epochs are explained")
reckon_expect_contains("${out}" "magnetometer 1e+03 Hz" "the detected magnetometer rate is shown")
foreach(name year2100 accel30digits lat91 tiny jitter)
  reckon_expect_absent(${TMP}/${name}.csv "a refused run writes no output")
endforeach()
