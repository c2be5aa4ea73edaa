# reckon: dead reckoning with GPS drift correction and a least-squares path smoother for tracking collars.
cmake_minimum_required(VERSION 3.18)
project(reckon VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RECKON_WERROR "Treat warnings as errors" OFF)
# libFuzzer targets for every reader (fuzz/), with the whole build under ASan and UBSan; needs clang (CXX=clang++-14).
# The tests are built from the same instrumented objects (scripts/test_sanitized.sh runs them); the benchmarks are
# left out. -O1 and line tables keep the suite fast enough to run and its reports readable.
option(RECKON_FUZZ "Build the fuzz targets in fuzz/ and the tests under ASan and UBSan (clang only)" OFF)
if(RECKON_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RECKON_FUZZ needs clang: configure with CXX=clang++-14 (Debian: clang-14, libclang-rt-14-dev)")
  endif()
  # float-cast-overflow is not part of -fsanitize=undefined: an out-of-range double->integer cast is exactly the
  # bug a far-off time stamp used to cause.
  set(RECKON_SANITIZE address,undefined,float-cast-overflow)
  # -ffp-contract=off: clang fuses a*b+c by default (at compile time too, where the operands are constants), GCC on
  # x86-64 without FMA never does; the tests that compare results bit for bit, or to 1e-9 m at arguments of 2e7
  # rad, need the release build's arithmetic (DeadReckon.ReproducesAPathWhoseEpochsWereMadeFromIt and
  # cli.sample_regenerates failed without it).
  # The fuzzers' coverage instrumentation (fuzzer-no-link: a counter per edge and a hook on every comparison) goes
  # only where the fuzz targets reach, core/ and core/io/ (reckon_fuzz_coverage below): everywhere else it only
  # slowed the instrumented tests, the smoother's by 20-40 times against the release build (docs/fuzzing.md).
  add_compile_options(-fsanitize=${RECKON_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer
                      -gline-tables-only -O1 -ffp-contract=off)
  add_link_options(-fsanitize=${RECKON_SANITIZE})
  # One object per 8 sources (CMake's unity build): CI builds this tree from scratch beside the release one, and the
  # sources of one folder share most of their headers (Eigen, Ceres, gtest) and template instances, which each
  # object otherwise parses and optimises again (docs/fuzzing.md, "Where CI's time goes").
  set(CMAKE_UNITY_BUILD ON CACHE BOOL "Build the instrumented tree in unity batches")
endif()
# CI's release build (scripts/test.sh) compiles the libraries, apps/ and the test folders in unity batches of 8 as
# the instrumented tree does: their sources share most of their headers (gtest, Eigen, CLI11, nlohmann/json,
# toml++), which each object otherwise parses and instantiates again, and CI builds from scratch (docs/fuzzing.md,
# "Where CI's time goes"). graph/ and core/prep are left out: optimisation, not parsing, is most of their time, and
# one batch would put their longest objects (outlier_tests, magcal) into one compile. Off by default: a developer's
# rebuild after changing one source then recompiles that source alone, not its batch of 8.
option(RECKON_UNITY_RELEASE "Build the libraries but graph/ and core/prep, apps/ and the tests in unity batches" OFF)
# The test suite under GCC's AddressSanitizer and UndefinedBehaviorSanitizer, without the fuzz targets (CI uses the
# clang tree above instead: docs/fuzzing.md); the benchmarks are left out.
option(RECKON_ASAN "Build reckon and its tests with -fsanitize=address,undefined (GCC or clang), -O1 -g1" OFF)
if(RECKON_ASAN)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -O1 -g1)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wshadow=local)  # GCC's; clang has no such option.
endif()
if(RECKON_WERROR)
  add_compile_options(-Werror)
endif()

# Every dependency comes from a Debian 12 package; a missing one stops here and names the package.
include(cmake/RequirePackage.cmake)
reckon_require_package(Eigen3 libeigen3-dev 3.3 NO_MODULE)
reckon_require_package(Ceres libceres-dev 2.0)
# Debian ships GeographicLib's find module (no config file) in its own folder.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
reckon_require_package(GeographicLib libgeographiclib-dev "")
if(NOT TARGET GeographicLib::GeographicLib)
  add_library(GeographicLib::GeographicLib INTERFACE IMPORTED)
  set_target_properties(GeographicLib::GeographicLib PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${GeographicLib_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${GeographicLib_LIBRARIES}")
endif()
reckon_require_package(tomlplusplus libtomlplusplus-dev 3)
reckon_require_package(CLI11 libcli11-dev 2)
reckon_require_package(nlohmann_json nlohmann-json3-dev 3)
reckon_require_package(GTest libgtest-dev "")
reckon_require_package(benchmark libbenchmark-dev "")
reckon_require_package(OpenSSL libssl-dev "")  # SHA-256 of inputs in run records (checkable with sha256sum)
reckon_require_package(netCDF libnetcdf-dev 4.7)  # epochs and tracks in netCDF-4 beside CSV (docs/formats.md)
# Collar clocks in local time: IANA zones from the system tz database (tzdata), with their DST rules.
reckon_require_package(date libhowardhinnant-date-dev "" CONFIG)
find_package(Threads REQUIRED)

# Ceres must have SuiteSparse: the smoother's SPARSE_NORMAL_CHOLESKY runs on CHOLMOD.
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_LIBRARIES Ceres::ceres)
check_cxx_source_compiles("
  #include <ceres/internal/config.h>
  #ifdef CERES_NO_SUITESPARSE
  #error no suitesparse
  #endif
  int main() { return 0; }" RECKON_CERES_HAS_SUITESPARSE)
unset(CMAKE_REQUIRED_LIBRARIES)
if(NOT RECKON_CERES_HAS_SUITESPARSE)
  message(FATAL_ERROR "Ceres was built without SuiteSparse; install Debian's libceres-dev and libsuitesparse-dev")
endif()
message(STATUS "Ceres ${Ceres_VERSION}: built with SuiteSparse (SPARSE_NORMAL_CHOLESKY available)")

set(RECKON_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
configure_file(core/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/core/version.h @ONLY)

# One library per source folder (core/, core/io/, core/prep/, eval/, ...), each linking only what it uses; sources
# are globbed per folder (not recursively), so that each folder is its own unit of work. docs/architecture.md
# draws the graph these lines make.
function(reckon_library name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${dir}/*.cc)
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC ${RECKON_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
  target_link_libraries(${name} PUBLIC ${ARGN})
endfunction()

# The ground: types, errors, the local frame, track interpolation, progress and the thread pool.
reckon_library(reckon_core core GeographicLib::GeographicLib Threads::Threads)
# Readers, writers, deployment and study descriptions, run records.
reckon_library(reckon_io core/io reckon_core date::date-tz tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
               OpenSSL::Crypto netCDF::netcdf)
# Sensor preparation: GPS filter and ground truth, magnetometer calibration, heading, epochs, speed model.
reckon_library(reckon_prep core/prep reckon_io reckon_core Eigen3::Eigen)
reckon_library(reckon_sim sim reckon_io reckon_core Eigen3::Eigen)
reckon_library(reckon_baselines baselines reckon_core)
reckon_library(reckon_graph graph reckon_core Eigen3::Eigen Ceres::ceres)
# graph/ is one library with a face (graph/*.h: Smooth, its options and result, the noise calibration) and its
# stages behind it in graph/internal/ (namespace reckon::graph_internal), compiled into the same library.
file(GLOB reckon_graph_internal_srcs CONFIGURE_DEPENDS graph/internal/*.cc)
target_sources(reckon_graph PRIVATE ${reckon_graph_internal_srcs})
# The study evaluation above the methods: scoring, the method dispatch, the comparison, reports.
reckon_library(reckon_eval eval reckon_graph reckon_baselines reckon_prep reckon_io reckon_core)
# reckon_fuzz_coverage(TARGET...): the libFuzzer coverage instrumentation, on the code the fuzz targets run.
function(reckon_fuzz_coverage)
  if(RECKON_FUZZ)
    foreach(target ${ARGN})
      target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
    endforeach()
  endif()
endfunction()
reckon_fuzz_coverage(reckon_core reckon_io)
if(RECKON_UNITY_RELEASE)
  set_target_properties(reckon_core reckon_io reckon_sim reckon_baselines reckon_eval
                        PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endif()

add_subdirectory(apps)

enable_testing()
add_subdirectory(tests)
if(NOT RECKON_ASAN AND NOT RECKON_FUZZ)
  add_subdirectory(bench)
endif()
if(RECKON_FUZZ)
  add_subdirectory(fuzz)
endif()
