# One libFuzzer executable per reader: fuzz/<name>.cc -> fuzz_<name>. `make fuzzers` builds them all;
# fuzz/run.sh builds, seeds from data/ and runs each for a bounded time.
file(GLOB fuzz_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM fuzz_srcs ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_support.cc)
add_custom_target(fuzzers)
# The support code compiled once for all the targets.
add_library(fuzz_support OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_support.cc)
target_link_libraries(fuzz_support PUBLIC reckon_io)
reckon_fuzz_coverage(fuzz_support)
foreach(src ${fuzz_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(fuzz_${name} ${src})
  target_link_libraries(fuzz_${name} PRIVATE fuzz_support reckon_io)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  reckon_fuzz_coverage(fuzz_${name})
  add_dependencies(fuzzers fuzz_${name})
endforeach()
# The CSV target takes a depth column on to the epochs' depth rates (core/prep/depth_rate.cc, which uses nothing
# else of reckon_prep): its one source, rather than the library, so that a tree built for the fuzzers alone
# (scripts/test.sh with RECKON_SANITIZE=0) does not compile the rest of core/prep.
target_sources(fuzz_csv_readers PRIVATE ${RECKON_SOURCE_DIR}/core/prep/depth_rate.cc)
