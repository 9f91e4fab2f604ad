find_package(benchmark REQUIRED)
file(GLOB KINERR_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
add_executable(kinerr_bench ${KINERR_BENCH_SOURCES})
target_link_libraries(kinerr_bench PRIVATE kinerr::app benchmark::benchmark_main)

# The resource cost model's constants, measured (docs/resources.md); needs only the library.
add_executable(kinerr_calibrate_resources calibrate_resources.cpp)
target_link_libraries(kinerr_calibrate_resources PRIVATE kinerr::app)

# The SE(3) Gaussian-versus-Monte-Carlo sweep behind docs/accuracy.md (CSV on stdout).
add_executable(kinerr_se3_gaussian_sweep se3_gaussian_sweep.cpp)
target_link_libraries(kinerr_se3_gaussian_sweep PRIVATE kinerr::kinerr)
