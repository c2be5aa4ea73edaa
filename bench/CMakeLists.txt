# Benchmarks are programs that print figures; they are built with everything else but never run as tests. They
# use the libraries (the study engine is eval/), never apps/.
# Each bench/*.cc is its own executable (bench_<name>).
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(bench_${name} ${src})
  target_link_libraries(bench_${name} PRIVATE reckon_eval reckon_sim
                        benchmark::benchmark)
endforeach()
# The scaling and netCDF-input benchmarks run the real binary in child processes, so that each size's peak memory is its own.
foreach(name scaling netcdf_input)
  target_compile_definitions(bench_${name} PRIVATE RECKON_BINARY="$<TARGET_FILE:reckon>")
  add_dependencies(bench_${name} reckon)
endforeach()
