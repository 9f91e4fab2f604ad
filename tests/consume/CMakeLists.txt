cmake_minimum_required(VERSION 3.20)
project(arm_error LANGUAGES CXX)

find_package(kinerr 0.1 REQUIRED)

add_executable(arm_error main.cpp)
target_link_libraries(arm_error PRIVATE kinerr::kinerr)
