# Measurement tools behind the documentation (scripts/accuracy_report.py calls them).
add_executable(kinerr_accuracy_tool accuracy_tool.cpp)
target_link_libraries(kinerr_accuracy_tool PRIVATE kinerr::app)

# The property matrix's sweep (docs/accuracy.md); shares tests/property_matrix.hpp with the test.
add_executable(kinerr_property_sweep property_sweep.cpp)
target_include_directories(kinerr_property_sweep PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(kinerr_property_sweep PRIVATE kinerr::app)
