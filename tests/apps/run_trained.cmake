# `reckon run --train-on` on the sample study: DR and DCDR get the paper's regression on the training deployment's
# GPS speed, the smoother by default its own fit to that deployment's 1 Hz GPS (--smoother-prior regression gives it
# the paper's line). The run record says which, and the line it was given.
include(${CMAKE_CURRENT_LIST_DIR}/lib/cli.cmake)
set(train ${DATA}/sample/d01/t1/deployment.toml)
set(target ${DATA}/sample/d01/t2/deployment.toml)
foreach(prior displacement regression)
  reckon_run(EXPECT_RC 0 ARGS run ${target} --method smoother --fixes-per-hour 12 --train-on ${train}
             --smoother-prior ${prior} --out ${TMP}/${prior} OUT_VAR out_${prior})
  file(READ ${TMP}/${prior}/run.json record)
  string(JSON recorded GET "${record}" options smoother_prior)
  if(NOT recorded STREQUAL prior)
    message(FATAL_ERROR "run.json records smoother_prior '${recorded}', expected '${prior}'")
  endif()
  string(JSON m_${prior} GET "${record}" results speed_model_given m_mps_per_g)
  # The speed model's choice by held-out fixes is printed and recorded: here, with a fix every 5 minutes over
  # half an hour, too few interior fixes for it, and the record says why.
  string(JSON speed_chosen GET "${record}" results dr_noise speed_model_choice chosen)
  if(NOT speed_chosen MATCHES "^(fitted|as given|not chosen \\(.+\\))$")
    message(FATAL_ERROR "run.json's speed_model_choice.chosen is '${speed_chosen}'")
  endif()
  reckon_expect_contains("${out_${prior}}" "speed model chosen ${speed_chosen}" "run prints the speed model's choice")
endforeach()
reckon_expect_contains("${out_displacement}" "by the smoother on its 1 Hz GPS" "the displacement prior is named")
if(out_regression MATCHES "by the smoother on its 1 Hz GPS")
  message(FATAL_ERROR "--smoother-prior regression still reports the displacement fit")
endif()
if(m_displacement EQUAL m_regression)
  message(FATAL_ERROR "the two priors gave the smoother the same m (${m_displacement})")
endif()
# DCDR always gets the paper's regression: the same m as the smoother's regression prior.
reckon_run(EXPECT_RC 0 ARGS run ${target} --method dcdr --fixes-per-hour 12 --train-on ${train} --out ${TMP}/dcdr)
file(READ ${TMP}/dcdr/run.json record)
string(JSON m_dcdr GET "${record}" results speed_model_given m_mps_per_g)
if(NOT m_dcdr EQUAL m_regression)
  message(FATAL_ERROR "DCDR's m ${m_dcdr} should be the regression's ${m_regression}")
endif()
