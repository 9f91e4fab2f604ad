find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test file; a new tests/test_*.cpp joins the suite without editing this file.
file(GLOB KINERR_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
# KINERR_PRECOMPILE_HEADERS: the first test builds the header, the others reuse it (every test has
# the same compile options and definitions). ccache caches PCH users only with this sloppiness.
set(KINERR_TEST_PCH_OWNER "")
set(KINERR_TEST_LAUNCHER ${CMAKE_CXX_COMPILER_LAUNCHER})
if(KINERR_PRECOMPILE_HEADERS AND CMAKE_CXX_COMPILER_LAUNCHER MATCHES "ccache")
  set(KINERR_TEST_LAUNCHER ${CMAKE_COMMAND} -E env
      CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
      ${CMAKE_CXX_COMPILER_LAUNCHER})
endif()
foreach(source IN LISTS KINERR_TEST_SOURCES)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  if(KINERR_PRECOMPILE_HEADERS)
    set_target_properties(${name} PROPERTIES CXX_COMPILER_LAUNCHER "${KINERR_TEST_LAUNCHER}")
    if(NOT KINERR_TEST_PCH_OWNER)
      target_precompile_headers(${name} PRIVATE
        <algorithm> <cmath> <complex> <filesystem> <fstream> <functional> <map> <memory>
        <numbers> <sstream> <string> <vector>
        <gtest/gtest.h> <Eigen/Dense> <nlohmann/json.hpp>
        "${PROJECT_SOURCE_DIR}/include/kinerr/core/errors.hpp"
        "${PROJECT_SOURCE_DIR}/include/kinerr/core/grid.hpp"
        "${PROJECT_SOURCE_DIR}/include/kinerr/core/random.hpp"
        "${PROJECT_SOURCE_DIR}/include/kinerr/circle/joint_error_families.hpp"
        "${PROJECT_SOURCE_DIR}/include/kinerr/se2/factorize.hpp"
        "${PROJECT_SOURCE_DIR}/include/kinerr/se2/spectrum.hpp"
        "${PROJECT_SOURCE_DIR}/include/kinerr/se2/exact.hpp"
        "${PROJECT_SOURCE_DIR}/include/kinerr/app/config.hpp"
        "${PROJECT_SOURCE_DIR}/include/kinerr/app/run.hpp")
      set(KINERR_TEST_PCH_OWNER ${name})
    else()
      target_precompile_headers(${name} REUSE_FROM ${KINERR_TEST_PCH_OWNER})
    endif()
  endif()
  target_link_libraries(${name} PRIVATE kinerr::app GTest::gtest_main GTest::gmock)
  # src/: the tests of kinerr's private headers (core/parallel_for.hpp, core/sincos.hpp).
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(${name} PRIVATE
    KINERR_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    KINERR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endforeach()

if(TARGET kinerr_cli)
  file(GLOB KINERR_CLI_TEST_SCRIPTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_*.sh)
  foreach(script IN LISTS KINERR_CLI_TEST_SCRIPTS)
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME cli_${name} COMMAND bash ${script} $<TARGET_FILE:kinerr_cli>
             ${PROJECT_SOURCE_DIR})
    set_tests_properties(cli_${name} PROPERTIES TIMEOUT 900)
  endforeach()
endif()

# `cmake --install` into a temporary prefix, then a downstream project (tests/consume) that
# find_package(kinerr)s it, links kinerr::app and checks its own result.
if(KINERR_INSTALL)
  add_test(NAME install_and_consume
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consume/run_consume.sh ${CMAKE_COMMAND}
                   ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(install_and_consume PROPERTIES TIMEOUT 600)
endif()

# The include graph points down the layers and has no circle (docs/architecture.md).
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME check_layers
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layers.py
                   ${PROJECT_SOURCE_DIR})
endif()

# Every C++ file of the tree is what clang-format makes of it (the root .clang-format).
find_program(KINERR_CLANG_FORMAT NAMES clang-format-14)
if(KINERR_CLANG_FORMAT)
  add_test(NAME check_format
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_format.sh ${KINERR_CLANG_FORMAT})
endif()

# Orocos KDL (LGPL) is the independent forward-kinematics reference of the SE(3) arms; it is
# linked into that test only, never into kinerr.
if(TARGET test_se3_fk)
  find_package(orocos_kdl REQUIRED)
  target_link_libraries(test_se3_fk PRIVATE ${orocos_kdl_LIBRARIES})
  target_include_directories(test_se3_fk PRIVATE ${orocos_kdl_INCLUDE_DIRS})
endif()
