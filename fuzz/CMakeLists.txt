# libFuzzer targets for the loaders (scripts/fuzz.sh). Needs clang and a build whose
# KINERR_SANITIZE includes fuzzer-no-link (the library is then instrumented for coverage).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "KINERR_BUILD_FUZZERS needs clang (CMAKE_CXX_COMPILER=clang++-14)")
endif()
if(NOT "fuzzer-no-link" IN_LIST KINERR_SANITIZE)
  message(FATAL_ERROR "KINERR_BUILD_FUZZERS needs KINERR_SANITIZE to include fuzzer-no-link, e.g. "
                      "\"fuzzer-no-link;address;undefined\"")
endif()

foreach(name fuzz_config fuzz_samples)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE kinerr::app)
  # The link brings libFuzzer's main; the sanitizers come from KINERR_SANITIZE.
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE KINERR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
