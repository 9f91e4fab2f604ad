# Two libraries, one per side of the line between numerics and application:
#   kinerr::kinerr  core/, circle/, se2/: the numerics (Eigen only in its public interface);
#   kinerr::app     app/: configurations, the run pipeline, files, pictures and resource limits
#                   (yaml-cpp and Cairo privately, nlohmann/json publicly: its headers speak
#                   JSON), used by the CLI and the Python module.
set(KINERR_WARNING_OPTIONS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    $<$<BOOL:${KINERR_WARNINGS_AS_ERRORS}>:-Werror>)

add_library(kinerr
  core/bessel.cpp
  core/grid.cpp
  core/parallel.cpp
  core/progress.cpp
  core/provenance.cpp
  core/quadrature.cpp
  core/sobol.cpp
  core/simd_kernels.cpp
  circle/joint_error.cpp
  circle/joint_error_families.cpp
  circle/line_error.cpp
  circle/spread.cpp
  so3/wigner.cpp
  so3/spectrum.cpp
  so3/marginals.cpp
  se2/lie.cpp
  se2/link_error_models.cpp
  se2/chain.cpp
  se2/factors.cpp
  se2/link_error.cpp
  se2/factorize.cpp
  se2/spectrum.cpp
  se2/synthesis.cpp
  se2/exact.cpp
  se2/radial_window.cpp
  se2/singular_terms.cpp
  se2/accuracy.cpp
  se2/error_control.cpp
  se2/resolution.cpp
  se2/diagnostics.cpp
  se2/gaussian.cpp
  se2/sampling.cpp
  se2/tool_frame.cpp
  se2/queries.cpp
  se2/query_monte_carlo.cpp
  se2/query_report.cpp
  se2/sensitivity.cpp
  se3/group.cpp
  se3/chain.cpp
  se3/urdf.cpp
  se3/sampling.cpp
  se3/gaussian.cpp
  se3/queries.cpp
  se3/position_density.cpp
)
add_library(kinerr::kinerr ALIAS kinerr)
# Nothing in these files reads errno: without it sqrt stays one instruction and exp, atan2 skip
# libm's errno wrappers (the exact reference's quadrature spends a third of its time in them).
# The values are the same: the same correctly rounded sqrt and the same libm kernels.
set_source_files_properties(core/bessel.cpp se2/exact.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
# The SE(3) sampler's blocks vectorise only without errno (sqrt, log) and when comparisons may not
# trap (detail::sincos_in_range()'s range select is then if-converted); nothing in kinerr reads
# errno or enables FP traps.
set_source_files_properties(se3/sampling.cpp PROPERTIES COMPILE_OPTIONS
                            "-fno-math-errno;-fno-trapping-math")
if(KINERR_ENABLE_OPENMP)
  find_package(OpenMP REQUIRED)
  target_link_libraries(kinerr PRIVATE OpenMP::OpenMP_CXX)
  # Eigen must not split its own products across threads: results would depend on the count.
  target_compile_definitions(kinerr PRIVATE EIGEN_DONT_PARALLELIZE)
endif()
target_compile_features(kinerr PUBLIC cxx_std_20)
set_target_properties(kinerr PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(kinerr
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kinerr
  PUBLIC Eigen3::Eigen
  PRIVATE Threads::Threads PkgConfig::URDFDOM)
if(KINERR_IS_TOP_LEVEL)
  target_compile_options(kinerr PRIVATE ${KINERR_WARNING_OPTIONS})
endif()

add_library(kinerr_app
  app/csv.cpp
  app/yaml_field.cpp
  app/config_chain.cpp
  app/config.cpp
  app/limits.cpp
  app/resources.cpp
  app/run_densities.cpp
  app/run.cpp
  app/fourier_setup.cpp
  app/cross_check.cpp
  app/io.cpp
  app/plot_canvas.cpp
  app/plot.cpp
  app/plot_spatial.cpp
  app/sweep.cpp
  app/allocate_config.cpp
  app/allocate.cpp
  app/provenance_json.cpp
  app/output_set.cpp
  app/sha256.cpp
  app/spatial_config.cpp
  app/spatial_run.cpp
)
add_library(kinerr::app ALIAS kinerr_app)
set_target_properties(kinerr_app PROPERTIES EXPORT_NAME app POSITION_INDEPENDENT_CODE ON)
target_link_libraries(kinerr_app
  PUBLIC kinerr::kinerr nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp PkgConfig::CAIRO Threads::Threads)
target_include_directories(kinerr_app PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
if(KINERR_IS_TOP_LEVEL)
  target_compile_options(kinerr_app PRIVATE ${KINERR_WARNING_OPTIONS})
endif()
