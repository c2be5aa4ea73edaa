# Benchmarks are programs that print figures; they are built with everything else but never run as tests.
# Each bench/*.cc is its own executable (bench_<name>).
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(bench_${name} ${src})
  target_link_libraries(bench_${name} PRIVATE reckon_app reckon_graph reckon_baselines reckon_sim reckon_core
                        benchmark::benchmark)
endforeach()
