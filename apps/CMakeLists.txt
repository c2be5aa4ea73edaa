# The subcommands form a library (reckon_app) so that tests/apps can drive them in-process; the executable is main().
# They only parse options, call the libraries (the study engine is eval/) and print.
file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM app_srcs ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
add_library(reckon_app STATIC ${app_srcs})
target_link_libraries(reckon_app PUBLIC reckon_eval reckon_sim CLI11::CLI11)
add_executable(reckon main.cc)
target_link_libraries(reckon PRIVATE reckon_app)
