find_package(CLI11 REQUIRED)
add_executable(kinerr_cli main.cpp)
set_target_properties(kinerr_cli PROPERTIES OUTPUT_NAME kinerr)
target_link_libraries(kinerr_cli PRIVATE kinerr::app CLI11::CLI11)
