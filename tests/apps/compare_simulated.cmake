# The whole chain on the real binary: simulate a small study, compare every method on it, and check the outputs a
# user and another program read. The same run with one and with two threads must give the same bytes.
include(${CMAKE_CURRENT_LIST_DIR}/lib/cli.cmake)
reckon_run(EXPECT_RC 0 ARGS simulate --study --out ${TMP}/study --seed 11 --individuals 2 --min-trials 2
           --max-trials 2 --minutes 25)
reckon_expect_file(${TMP}/study/study.toml)
foreach(threads 1 2)
  reckon_run(EXPECT_RC 0 ARGS compare ${TMP}/study --out ${TMP}/cmp${threads} --fixes-per-hour 60,12
             --threads ${threads} OUT_VAR out)
endforeach()
reckon_expect_contains("${out}" "Table 1" "Table 1 is printed")
reckon_expect_contains("${out}" "chosen with seed 2016" "the training seed is printed")
foreach(f table1.md table1.csv table1_vs_true.md summary.json sweep.csv run.json figures/sweep_vs_gps_rms.png
          figures/sweep_vs_gps_dp.png figures/sweep_vs_true_rms.png)
  reckon_expect_file(${TMP}/cmp1/${f})
endforeach()
file(GLOB paths ${TMP}/cmp1/figures/path_*.png)
if(NOT paths)
  message(FATAL_ERROR "no Figure-5-style path figure was written")
endif()
file(GLOB tracks ${TMP}/cmp1/tracks/*/dcdr_12.csv)
list(LENGTH tracks n_tracks)
if(NOT n_tracks EQUAL 2)
  message(FATAL_ERROR "expected the DCDR track of the 2 scored trials at 12 fixes/h, found ${n_tracks}")
endif()

# summary.json has the shape other programs rely on (issue 4).
file(READ ${TMP}/cmp1/summary.json summary)
foreach(method gps dr dcdr smoother smoother_selfcal)
  foreach(rate 60 12)
    foreach(key rms_m dp distance_km)
      string(JSON v GET "${summary}" methods ${method} ${rate} ${key} median)
      string(JSON v GET "${summary}" methods_vs_true ${method} ${rate} ${key} median)
    endforeach()
  endforeach()
endforeach()
string(JSON scored GET "${summary}" trials_scored)
if(NOT scored EQUAL 2)
  message(FATAL_ERROR "2 individuals x 2 trials with one training trial each: expected 2 scored, got ${scored}")
endif()
string(JSON seed GET "${summary}" seed)
if(NOT seed EQUAL 2016)
  message(FATAL_ERROR "summary.json seed ${seed}, expected the default 2016")
endif()
# GPS alone at 12 fixes/h must underestimate distance (straight lines cut corners): D_p < 1.
string(JSON dp GET "${summary}" methods_vs_true gps 12 dp median)
if(NOT dp LESS 1.0)
  message(FATAL_ERROR "GPS alone at 12 fixes/h should underestimate distance, got D_p ${dp}")
endif()

# The 1 Hz GPS reference scored against the simulated true path, at each rate.
foreach(rate 60 12)
  string(JSON ref_dp GET "${summary}" reference_vs_true ${rate} dp median)
  string(JSON ref_rms GET "${summary}" reference_vs_true ${rate} rms_m median)
endforeach()
reckon_expect_contains("${out}" "1 Hz GPS reference against the true path" "the reference's own error is printed")

# The speed models each individual's trials used: the paper's regression (DR, DCDR) and the smoother's prior,
# fitted to displacement by default; with --smoother-prior regression the two are the same line.
foreach(individual d01 d02)
  string(JSON m_reg GET "${summary}" speed_models ${individual} regression m_mps_per_g)
  string(JSON m_prior GET "${summary}" speed_models ${individual} smoother_prior m_mps_per_g)
  string(JSON how GET "${summary}" speed_models ${individual} smoother_prior method)
  if(NOT how STREQUAL "displacement" OR m_reg EQUAL m_prior)
    message(FATAL_ERROR "${individual}: expected a displacement-fitted smoother prior beside the regression, got "
                        "${how} with m ${m_prior} (regression ${m_reg})")
  endif()
endforeach()
reckon_run(EXPECT_RC 0 ARGS compare ${TMP}/study --out ${TMP}/cmp_reg --fixes-per-hour 12 --no-figures
           --smoother-prior regression)
file(READ ${TMP}/cmp_reg/summary.json summary_reg)
string(JSON m_reg GET "${summary_reg}" speed_models d01 regression m_mps_per_g)
string(JSON m_prior GET "${summary_reg}" speed_models d01 smoother_prior m_mps_per_g)
if(NOT m_reg EQUAL m_prior)
  message(FATAL_ERROR "--smoother-prior regression: the prior m ${m_prior} should be the regression's ${m_reg}")
endif()

# Determinism: the thread count does not change a byte of the results.
file(GLOB_RECURSE track_files RELATIVE ${TMP}/cmp1 ${TMP}/cmp1/tracks/*.csv)
foreach(f summary.json table1.csv sweep.csv ${track_files})
  file(SHA256 ${TMP}/cmp1/${f} a)
  file(SHA256 ${TMP}/cmp2/${f} b)
  if(NOT a STREQUAL b)
    message(FATAL_ERROR "${f} differs between --threads 1 and --threads 2")
  endif()
endforeach()
