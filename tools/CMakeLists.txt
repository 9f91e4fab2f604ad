# Measurement tools behind the documentation (scripts/accuracy_report.py calls them).
add_executable(kinerr_accuracy_tool accuracy_tool.cpp)
target_link_libraries(kinerr_accuracy_tool PRIVATE kinerr::app)
