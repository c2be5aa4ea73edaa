# Numeric options (issue 13): NaN, infinities, signs, fractions and values out of range are usage errors (exit
# status 2) naming the option, the same in every subcommand, refused before any output exists. Study manifests
# with unknown keys or wrong types name the key and line.
include(${CMAKE_CURRENT_LIST_DIR}/lib/cli.cmake)
set(toml ${DATA}/sample/d01/t1/deployment.toml)
set(study ${DATA}/sample)

# refuse(<expected text> <args...>): reckon exits 2 and prints the text; --out (always ${TMP}/refused) stays absent.
function(refuse expected)
  reckon_run(EXPECT_RC 2 ARGS ${ARGN} OUT_VAR out)
  reckon_expect_contains("${out}" "${expected}" "reckon ${ARGN}")
  reckon_expect_absent(${TMP}/refused "a refused run's output")
endfunction()
set(o --out ${TMP}/refused)
set(bad_number "is not a finite decimal number")
set(bad_count "is not a whole number")

# The speed model: the same rule in run and compare.
foreach(model "-1,-5" "1e308,1e308" "0,0.2" "nan,0.2" "6.2,inf" "6.2")
  refuse("--speed-model '${model}'" run ${toml} --method dr --speed-model ${model} ${o})
  refuse("--speed-model '${model}'" compare ${study} --speed-model ${model} ${o})
endforeach()
# Fix rates, in run and compare.
foreach(rate 0 -1 nan inf 3601)
  refuse("--fixes-per-hour" run ${toml} --fixes-per-hour ${rate} ${o})
  refuse("--fixes-per-hour" compare ${study} --fixes-per-hour 12,${rate} ${o})
endforeach()
refuse("--table-fixes-per-hour: 'nan' ${bad_number}" compare ${study} --table-fixes-per-hour nan ${o})
# Counts never wrap: -1 is not 2^64 - 1.
refuse("--cross-validate: '-1' ${bad_count}" run ${toml} --cross-validate -1 ${o})
refuse("--cross-validate: 1 is outside [2, 1000000]" run ${toml} --cross-validate 1 ${o})
refuse("--seed: '-1' ${bad_count}" compare ${study} --seed -1 ${o})
refuse("--seed: '1.5' ${bad_count}" simulate --seed 1.5 ${o})
refuse("--seed: '-1' ${bad_count}" simulate --seed -1 ${o})
refuse("--seed: '99999999999999999999'" simulate --seed 99999999999999999999 ${o})
refuse("--threads: '-2' ${bad_count}" compare ${study} --threads -2 ${o})
# batch's --threads is a count too (it was CLI11's "Could not convert"), and so is its --cross-validate.
refuse("--threads: '-2' ${bad_count}" batch ${study} --threads -2 ${o})
refuse("--threads: '1e3' ${bad_count}" batch ${study} --threads 1e3 ${o})
refuse("--cross-validate: '-1' ${bad_count}" batch ${study} --cross-validate -1 ${o})
# Outliers: an absurd displacement used to write NaN tables.
refuse("--outlier-max-m: value 1e+300 is outside" compare ${study} --outlier-max-m 1e300 ${o})
refuse("--outlier-fraction: 'nan' ${bad_number}" compare ${study} --outlier-fraction nan ${o})
# The deployment settings as options: NaN no longer falls back to the default silently, in every subcommand.
foreach(option --epoch-s --gap-s --max-h-acc-m --stationary-vedba-g)
  refuse("${option}: 'nan' ${bad_number}" epochs ${toml} ${option} nan ${o})
  refuse("${option}: 'nan' ${bad_number}" run ${toml} ${option} nan ${o})
  refuse("${option}: 'nan' ${bad_number}" compare ${study} ${option} nan ${o})
endforeach()
refuse("--max-h-acc-m: value -1 is outside" epochs ${toml} --max-h-acc-m -1 ${o})
# A bad word option is blamed on the option, not on a line of the description.
refuse("--accel-units: kg not in" epochs ${toml} --accel-units kg ${o})
refuse("--mag-calibration: magic not in" run ${toml} --mag-calibration magic ${o})
# simulate: trial length and every physical setting.
foreach(minutes 0 -1 nan)
  refuse("--minutes" simulate --minutes ${minutes} ${o})
endforeach()
refuse("--lat: 'nan' ${bad_number}" simulate --lat nan ${o})
refuse("--start: '-5' ${bad_count}" simulate --start -5 ${o})
# An unknown option is a usage error too: status 2 like every other bad input.
refuse("--no-such-option" compare ${study} --no-such-option ${o})

# Study manifests: a typo in a key, a wrong type, and a manifest with no [[deployment]] are errors with the line.
set(seal ${DATA}/fixtures/furseal-trackreconstruction/deployment.toml)
file(WRITE ${TMP}/typo/study.toml "name = \"s\"\n[[deployment]]\npath = \"${seal}\"\nindividal = \"zz\"\n")
refuse("study.toml:4: unknown key 'individal' in [[deployment]]" compare ${TMP}/typo/study.toml ${o})
file(WRITE ${TMP}/type/study.toml "[[deployment]]\npath = \"${seal}\"\nindividual = 3\n")
refuse("study.toml:3: [[deployment]] individual must be a string, not an integer" compare ${TMP}/type/study.toml ${o})
file(WRITE ${TMP}/top/study.toml "nmae = \"s\"\n[[deployment]]\npath = \"${seal}\"\n")
refuse("study.toml:1: unknown key 'nmae'" compare ${TMP}/top/study.toml ${o})
file(WRITE ${TMP}/flat/study.toml "deployment = \"${seal}\"\n")
refuse("study.toml:1: deployment must be tables written [[deployment]]" compare ${TMP}/flat/study.toml ${o})
file(WRITE ${TMP}/empty/study.toml "name = \"nothing here\"\n")
refuse("neither a study manifest" compare ${TMP}/empty/study.toml ${o})
refuse("needs at least one [[deployment]]" compare ${TMP}/empty ${o})
# Deployment descriptions: a setting out of its range names the key and its line.
file(READ ${toml} description)
string(REPLACE "max_h_acc_m = 10.0" "max_h_acc_m = -3" spoiled "${description}")
file(WRITE ${TMP}/spoiled/deployment.toml "${spoiled}")
refuse("deployment.toml:7: max_h_acc_m: value -3 is outside" epochs ${TMP}/spoiled/deployment.toml ${o})
