# Sensor data that passes every check of its own but does not read as a collar on an animal: each still runs
# (exit 0, the same handling as before) and now says what to check, where before the track was silently wrong.
include(${CMAKE_CURRENT_LIST_DIR}/lib/cli.cmake)

# The accelerometer's axes upside down (collar z reads +0.8 g at rest).
reckon_copy_trial(${TMP}/flipped)
file(READ ${TMP}/flipped/deployment.toml toml)
string(REPLACE "axes = [\"+y\", \"-x\", \"+z\"]" "axes = [\"-y\", \"-x\", \"-z\"]" flipped "${toml}")
if(flipped STREQUAL toml)
  message(FATAL_ERROR "the sample's [accel] axes line was not found")
endif()
file(WRITE ${TMP}/flipped/deployment.toml "${flipped}")
reckon_run(EXPECT_RC 0 ARGS epochs ${TMP}/flipped/deployment.toml --out ${TMP}/flipped.csv OUT_VAR out)
reckon_expect_contains("${out}" "warning: the accelerometer's collar z reads +0.80 g (median)" "upside-down axes")

# A magnetometer stuck at one reading: one heading, give or take the tilt compensation.
reckon_copy_trial(${TMP}/stuck)
file(READ ${TMP}/stuck/mag.csv text)
string(REGEX REPLACE "\n([0-9.]+),[^\n]*" "\n\\1,100,20,-300" text "${text}")
file(WRITE ${TMP}/stuck/mag.csv "${text}")
reckon_run(EXPECT_RC 0 ARGS epochs ${TMP}/stuck/deployment.toml --out ${TMP}/stuck.csv OUT_VAR out)
reckon_expect_contains("${out}" "warning: the heading hardly changes over" "a stuck magnetometer")

# A 50 Hz accelerometer stamped in whole seconds, without rate_hz: most rows repeat the time before them.
reckon_copy_trial(${TMP}/seconds)
file(READ ${TMP}/seconds/accel.csv text)
string(REGEX REPLACE "\n([0-9]+)\\.[0-9]+," "\n\\1," text "${text}")
file(WRITE ${TMP}/seconds/accel.csv "${text}")
reckon_run(EXPECT_RC 0 ARGS epochs ${TMP}/seconds/deployment.toml --out ${TMP}/seconds.csv OUT_VAR out)
reckon_expect_contains("${out}" "% of its rows: a logger that stamps whole seconds writes that; give its rate_hz"
                       "whole-second stamps")

# The sample as recorded: none of the three.
reckon_copy_trial(${TMP}/plain)
reckon_run(EXPECT_RC 0 ARGS epochs ${TMP}/plain/deployment.toml --out ${TMP}/plain.csv OUT_VAR out)
string(FIND "${out}" "warning:" warned)
if(NOT warned EQUAL -1)
  message(FATAL_ERROR "the sample as recorded gave a warning:\n${out}")
endif()
