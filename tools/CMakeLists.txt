# Measurement tools behind the documentation (scripts/accuracy_report.py calls them).
add_executable(kinerr_accuracy_tool accuracy_tool.cpp)
target_link_libraries(kinerr_accuracy_tool PRIVATE kinerr::app)

# The property matrix's sweep (docs/accuracy.md); shares tests/property_matrix.hpp with the test.
add_executable(kinerr_property_sweep property_sweep.cpp)
target_include_directories(kinerr_property_sweep PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(kinerr_property_sweep PRIVATE kinerr::app)

# The spatial examples against an independent 1e7-sample Monte Carlo (docs/validation.md); shares
# tests/spatial_example_check.hpp with tests/test_spatial_examples.cpp.
add_executable(kinerr_spatial_examples_tool spatial_examples_tool.cpp)
target_include_directories(kinerr_spatial_examples_tool PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(kinerr_spatial_examples_tool PRIVATE KINERR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(kinerr_spatial_examples_tool PRIVATE kinerr::app)
