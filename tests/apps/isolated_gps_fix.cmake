# A GPS fix alone between two outages (issue 13, "simulated studies": `reckon compare` on simulated study seeds 5
# and 7 stopped with "fix N: time or position is not finite"). The 1 Hz ground truth low-passes the 5 Hz fixes, and
# a second with less than a quarter of the filter's weight around it cannot be filtered: it is left out and
# counted in the summary, and the smoother, given its fixes from that ground truth, runs. The study itself
# (the default simulated study, twice) takes minutes; this is its cause in the sample trial.
include(${CMAKE_CURRENT_LIST_DIR}/lib/cli.cmake)
reckon_copy_trial(${TMP}/t)
file(READ ${TMP}/t/gps.csv gps)
# The fix at 1700038880.0 kept alone: 3.2 s without a fix before it and 3 s after, each over the ground truth's
# largest gap of 2 s (core/prep/gps_prep.h).
string(REGEX REPLACE "\n170003887[7-9]\\.[0-9][^\n]*" "" gps "${gps}")
string(REGEX REPLACE "\n1700038880\\.[2-8][^\n]*" "" gps "${gps}")
string(REGEX REPLACE "\n170003888[12]\\.[0-9][^\n]*" "" gps "${gps}")
string(FIND "${gps}" "\n1700038880.0," alone)
string(FIND "${gps}" "\n1700038879.8," before)
string(FIND "${gps}" "\n1700038880.2," after)
if(alone EQUAL -1 OR NOT before EQUAL -1 OR NOT after EQUAL -1)
  message(FATAL_ERROR "the edit did not leave the fix at 1700038880.0 alone")
endif()
file(WRITE ${TMP}/t/gps.csv "${gps}")
# At 3600 fixes/h the smoother's fixes are every second of the ground truth (eval/run.cc), so a NaN second there
# would be one of them.
reckon_run(EXPECT_RC 0 ARGS run ${TMP}/t/deployment.toml --method smoother --fixes-per-hour 3600 --no-figure
           --out ${TMP}/run OUT_VAR out)
reckon_expect_contains("${out}" "1 s left out (an isolated fix between gaps cannot be low-passed)"
                       "the isolated second is counted in the summary")
reckon_expect_file(${TMP}/run/track.csv)
file(READ ${TMP}/run/track.csv track)
string(FIND "${track}" "nan" nan_at)
if(NOT nan_at EQUAL -1)
  message(FATAL_ERROR "the smoother's track holds a NaN")
endif()
