# One GoogleTest executable per source folder (tests/ mirrors the source layout); every test is registered with
# CTest. Tests find shared fixtures through RECKON_DATA_DIR (data/) and RECKON_SHARED_DIR (../shared/data).
include(GoogleTest)
set(RECKON_SHARED_DATA_DIR "${RECKON_SOURCE_DIR}/../shared/data" CACHE PATH "The workplace's shared recordings")

function(reckon_test_folder folder)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cc)
  if(NOT srcs)
    return()
  endif()
  string(REPLACE "/" "_" target ${folder}_tests)
  add_executable(${target} ${srcs})
  if(RECKON_UNITY_RELEASE)  # CI's release build (CMakeLists.txt); the instrumented tree is unity throughout.
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  endif()
  target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
    RECKON_DATA_DIR="${RECKON_SOURCE_DIR}/data"
    RECKON_SHARED_DIR="${RECKON_SHARED_DATA_DIR}"
    RECKON_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${folder})
endfunction()

file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)
# Eigen: the ellipse test checks the closed-form decomposition against its eigen-solver.
reckon_test_folder(core reckon_core Eigen3::Eigen)
reckon_test_folder(core/io reckon_io)
reckon_test_folder(core/prep reckon_prep)
reckon_test_folder(eval reckon_eval)
reckon_test_folder(sim reckon_sim reckon_eval)
reckon_test_folder(baselines reckon_baselines reckon_eval)
reckon_test_folder(graph reckon_graph reckon_sim reckon_eval)
# The per-epoch smoother, the oracle the collapsed one is tested against, is built into the graph tests only.
target_sources(graph_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/graph/per_epoch_smoother.cc)
reckon_test_folder(apps reckon_app)

# The command line, tested on the real binary: each tests/apps/*.cmake script is one CTest test.
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cmake)
foreach(script ${cli_tests})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli.${name}
           COMMAND ${CMAKE_COMMAND} -DRECKON=$<TARGET_FILE:reckon> -DDATA=${RECKON_SOURCE_DIR}/data
                   -DSHARED=${RECKON_SHARED_DATA_DIR} -DTMP=${CMAKE_CURRENT_BINARY_DIR}/tmp/cli.${name}
                   -P ${script})
  set_tests_properties(cli.${name} PROPERTIES LABELS cli)
endforeach()

# The sample study as a job array on a real single-node Slurm that the script starts and stops (munged, slurmctld,
# slurmd from Debian's slurm-wlm and munge); reported as skipped, naming the package, where they are not installed.
add_test(NAME cli.slurm_array
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/lib/slurm_array.sh $<TARGET_FILE:reckon> ${RECKON_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/tmp/cli.slurm_array ${CMAKE_COMMAND})
set_tests_properties(cli.slurm_array PROPERTIES LABELS cli SKIP_RETURN_CODE 77 TIMEOUT 300)

# The size limits of docs/architecture.md (files, functions, parameters), checked on the source tree itself.
find_program(RECKON_PYTHON3 python3 REQUIRED)
add_test(NAME check_sizes COMMAND ${RECKON_PYTHON3} ${RECKON_SOURCE_DIR}/scripts/check_sizes.py ${RECKON_SOURCE_DIR})
set_tests_properties(check_sizes PROPERTIES LABELS style)
