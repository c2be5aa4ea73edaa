# The smoother must beat the paper's method on data it was never tuned on (issue 9): three seeds of the reporting
# panel (docs/protocol.md: no choice is made on seeds 101-110), as small studies of 3 dogs x 3 trials, every rate
# from 120 down to 2 fixes per hour. The smoother's median 2D-RMS against the simulated true path may not exceed
# DCDR's at any rate on any of them.
include(${CMAKE_CURRENT_LIST_DIR}/lib/cli.cmake)
set(rates 120 60 12 6 4 2)
string(REPLACE ";" "," rate_list "${rates}")
foreach(seed 101 102 103)
  reckon_run(EXPECT_RC 0 ARGS simulate --study --out ${TMP}/s${seed} --seed ${seed} --individuals 3 --min-trials 3
             --max-trials 3)
  reckon_run(EXPECT_RC 0 ARGS compare ${TMP}/s${seed} --out ${TMP}/c${seed} --fixes-per-hour ${rate_list}
             --table-fixes-per-hour 12 --no-figures --tracks none)
  file(READ ${TMP}/c${seed}/summary.json summary)
  set(line "seed ${seed}, smoother / DCDR vs true:")
  foreach(rate ${rates})
    string(JSON s GET "${summary}" methods_vs_true smoother ${rate} rms_m median)
    string(JSON d GET "${summary}" methods_vs_true dcdr ${rate} rms_m median)
    string(APPEND line " ${rate}/h ${s} m / ${d} m;")
    if(s GREATER d)
      message(FATAL_ERROR "seed ${seed} at ${rate} fixes/h: the smoother's median 2D-RMS ${s} m is worse than "
                          "DCDR's ${d} m\n${line}")
    endif()
  endforeach()
  message(STATUS "${line}")
endforeach()
