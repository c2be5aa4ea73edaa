file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(reckon ${app_srcs})
target_link_libraries(reckon PRIVATE reckon_graph reckon_baselines reckon_sim reckon_core CLI11::CLI11)
