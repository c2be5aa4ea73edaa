# The subcommands form a library (reckon_app) so that tests/apps can drive them in-process; the executable is main().
# They only parse options, call the libraries (the study engine is eval/) and print.
file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM app_srcs ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
add_library(reckon_app STATIC ${app_srcs})
target_link_libraries(reckon_app PUBLIC reckon_eval reckon_sim CLI11::CLI11)
if(RECKON_UNITY_RELEASE)  # CI's release build (CMakeLists.txt).
  set_target_properties(reckon_app PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endif()
add_executable(reckon main.cc)
target_link_libraries(reckon PRIVATE reckon_app)
