# A real phyphox export given directly as a folder, the axis mapping on the command line (phone held flat, top
# forward: collar x = phone +y, collar y = phone +x, collar z = phone -z). Its fixes are all worse than 10 m, so the
# default threshold must stop with a message that says what to do.
include(${CMAKE_CURRENT_LIST_DIR}/lib/cli.cmake)
set(folder ${DATA}/fixtures/phyphox-walk-toulouse)
reckon_run(EXPECT_RC 2 ARGS epochs ${folder} --accel-axes +y,+x,-z --out ${TMP}/strict.csv OUT_VAR out)
reckon_expect_contains("${out}" "no GPS fix with accuracy" "unobservable positions")
if(EXISTS ${TMP}/strict.csv)
  message(FATAL_ERROR "a failed run must not leave an output file")
endif()
reckon_run(EXPECT_RC 0 ARGS epochs ${folder} --accel-axes +y,+x,-z --max-h-acc-m 50 --out ${TMP}/epochs.csv
           OUT_VAR out)
reckon_expect_contains("${out}" "dropped 4" "fixes dropped by the 50 m threshold are counted")
reckon_expect_file(${TMP}/epochs.csv)
# 105 s of walking: 52 whole 2 s windows.
reckon_count_lines(${TMP}/epochs.csv n)
math(EXPR epochs "${n} - 1")
if(epochs LESS 50 OR epochs GREATER 53)
  message(FATAL_ERROR "expected about 52 epochs from 105 s of data, got ${epochs}")
endif()
