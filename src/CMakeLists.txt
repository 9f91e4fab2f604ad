add_library(kinerr
  bessel.cpp
  config.cpp
  csv.cpp
  grid.cpp
  io.cpp
  joint_error.cpp
  joint_error_families.cpp
  parallel.cpp
  plot.cpp
  progress.cpp
  quadrature.cpp
  resources.cpp
  run.cpp
  se2_chain.cpp
  se2_diagnostics.cpp
  se2_accuracy.cpp
  se2_exact.cpp
  se2_queries.cpp
  se2_gaussian.cpp
  se2_link_error.cpp
  se2_resolution.cpp
  se2_sampling.cpp
  se2_spectrum.cpp
  se2_synthesis.cpp
  simd_kernels.cpp
  se2_tool_frame.cpp
)
add_library(kinerr::kinerr ALIAS kinerr)
# The Bessel kernels take square roots of positive values only: without errno, sqrt stays one
# instruction.
set_source_files_properties(bessel.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
if(KINERR_ENABLE_OPENMP)
  find_package(OpenMP REQUIRED)
  target_link_libraries(kinerr PRIVATE OpenMP::OpenMP_CXX)
  # Eigen must not split its own products across threads: results would depend on the count.
  target_compile_definitions(kinerr PRIVATE EIGEN_DONT_PARALLELIZE)
endif()
target_compile_features(kinerr PUBLIC cxx_std_20)
set_target_properties(kinerr PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(kinerr PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(kinerr
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp PkgConfig::CAIRO Threads::Threads)
if(KINERR_IS_TOP_LEVEL)
  target_compile_options(kinerr PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion $<$<BOOL:${KINERR_WARNINGS_AS_ERRORS}>:-Werror>)
endif()
