# Every subcommand answers --help, and the version is printed.
include(${CMAKE_CURRENT_LIST_DIR}/lib/cli.cmake)
reckon_run(EXPECT_RC 0 ARGS --version OUT_VAR out)
reckon_expect_contains("${out}" "reckon " "--version")
foreach(cmd epochs run batch compare simulate)
  reckon_run(EXPECT_RC 0 ARGS ${cmd} --help OUT_VAR out)
  reckon_expect_contains("${out}" "Usage" "${cmd} --help")
endforeach()
# No subcommand is a usage error (bad input: status 2, as every other), not a crash.
reckon_run(EXPECT_RC 2 ARGS OUT_VAR out)
# An unknown subcommand is named, with the ones there are.
reckon_run(EXPECT_RC 2 ARGS frobnicate --out ${TMP}/x OUT_VAR out)
reckon_expect_contains("${out}" "unknown subcommand 'frobnicate': choose epochs, run, batch, compare or simulate"
                       "an unknown subcommand")
