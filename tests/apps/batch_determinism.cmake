# `reckon batch` gives the same outputs, byte for byte (run records aside), on 1 and on 2 worker threads, and they
# are those `reckon run` writes for each deployment and method.
include(${CMAKE_CURRENT_LIST_DIR}/lib/batch.cmake)
set(s ${DATA}/sample)
reckon_write_manifest(${TMP}/study.toml ${s}/d01/t1/deployment.toml ${s}/d02/t2/deployment.toml
                      ${s}/d03/t1/deployment.toml)
set(common ${TMP}/study.toml --method dcdr,smoother --fixes-per-hour 12)
reckon_run(EXPECT_RC 0 ARGS batch ${common} --threads 1 --out ${TMP}/one OUT_VAR out1)
reckon_run(EXPECT_RC 0 ARGS batch ${common} --threads 2 --out ${TMP}/two OUT_VAR out2)
reckon_expect_contains("${out2}" "on 2 thread(s)" "the second batch ran on two threads")
reckon_expect_same_outputs(${TMP}/one ${TMP}/two "1 vs 2 threads")

# Six rows, each ok and scored against the 1 Hz GPS.
reckon_summary_rows(${TMP}/one/summary.csv rows)
list(LENGTH rows n)
if(NOT n EQUAL 6)
  message(FATAL_ERROR "expected 6 summary rows (3 deployments x 2 methods), got ${n}:\n${rows}")
endif()
foreach(row ${rows})
  if(NOT row MATCHES "^[0-9]+,[^,]+,(dcdr|smoother),ok,[1-9][0-9]*,[1-9][0-9]*,[1-9][0-9]*,[0-9.]+,[0-9.]+,,$")
    message(FATAL_ERROR "summary row not ok or not scored: ${row}")
  endif()
endforeach()
reckon_expect_contains("${out1}" "6 ok" "the table counts six ok runs")

# The batch's smoother output for one deployment equals `reckon run` on it.
reckon_run(EXPECT_RC 0 ARGS run ${s}/d02/t2/deployment.toml --method smoother --fixes-per-hour 12
           --out ${TMP}/single)
foreach(f track.csv fixes.csv bias.csv)
  file(SHA256 ${TMP}/single/${f} h_run)
  file(SHA256 ${TMP}/one/d02-t2/smoother/${f} h_batch)
  if(NOT h_run STREQUAL h_batch)
    message(FATAL_ERROR "batch's d02-t2/smoother/${f} differs from run's")
  endif()
endforeach()
# Without the map `run` gives the self-calibrated smoother its epochs too (its map draws DR at the smoother's own
# speed model, so with the map it keeps them).
reckon_run(EXPECT_RC 0 ARGS run ${s}/d02/t2/deployment.toml --method smoother --fixes-per-hour 12 --no-figure
           --out ${TMP}/single_given_up)
file(SHA256 ${TMP}/single_given_up/track.csv h_run)
file(SHA256 ${TMP}/one/d02-t2/smoother/track.csv h_batch)
if(NOT h_run STREQUAL h_batch)
  message(FATAL_ERROR "batch's d02-t2/smoother/track.csv differs from run's with the epochs given up")
endif()

# And DCDR's: `run` gives the deployment's epochs up to it (eval/run.h), `batch` keeps them for the next method.
# With the map, whose DR line `run` then draws before the method.
reckon_run(EXPECT_RC 0 ARGS run ${s}/d02/t2/deployment.toml --method dcdr --fixes-per-hour 12 --out ${TMP}/single_dcdr)
file(SHA256 ${TMP}/single_dcdr/track.csv h_run)
file(SHA256 ${TMP}/one/d02-t2/dcdr/track.csv h_batch)
if(NOT h_run STREQUAL h_batch)
  message(FATAL_ERROR "batch's d02-t2/dcdr/track.csv differs from run's")
endif()
file(READ ${TMP}/single_dcdr/figure/track.gp script)
reckon_expect_contains("${script}" "title 'DR'" "run's map draws the DR line made before the method")

# netCDF tracks too: HDF5 writes no time stamps into them (netCDF-4 turns object time tracking off).
set(nc ${TMP}/study.toml --method dcdr --fixes-per-hour 12 --format netcdf)
reckon_run(EXPECT_RC 0 ARGS batch ${nc} --threads 1 --out ${TMP}/nc1)
execute_process(COMMAND ${CMAKE_COMMAND} -E sleep 1.1)  # A time stamp in seconds would differ.
reckon_run(EXPECT_RC 0 ARGS batch ${nc} --threads 2 --out ${TMP}/nc2)
reckon_expect_file(${TMP}/nc1/d01-t1/dcdr/track.nc)
reckon_expect_same_outputs(${TMP}/nc1 ${TMP}/nc2 "netCDF, 1 vs 2 threads")
