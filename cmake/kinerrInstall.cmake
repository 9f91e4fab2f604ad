# `cmake --install`: headers, the library, the CLI (if built) and a CMake package
# (kinerrConfig.cmake, kinerrConfigVersion.cmake, exported target kinerr::kinerr) under
# LIBDIR/cmake/kinerr, so that other projects can `find_package(kinerr)`.
include(CMakePackageConfigHelpers)

set(KINERR_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/kinerr)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/kinerr DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp")
install(TARGETS kinerr kinerr_app EXPORT kinerrTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET kinerr_cli)
  install(TARGETS kinerr_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(EXPORT kinerrTargets NAMESPACE kinerr:: DESTINATION ${KINERR_INSTALL_CMAKEDIR})

# A static libkinerr.a does not carry its PRIVATE dependencies (yaml-cpp, Cairo, Threads and,
# when enabled, OpenMP): the exported target lists them as $<LINK_ONLY:...>, so the package must
# find them for consumers.
get_target_property(KINERR_LIBRARY_TYPE kinerr TYPE)
if(KINERR_LIBRARY_TYPE STREQUAL "STATIC_LIBRARY")
  set(KINERR_STATIC_LIBRARY ON)
else()
  set(KINERR_STATIC_LIBRARY OFF)
endif()
get_target_property(KINERR_LINKED kinerr LINK_LIBRARIES)
if("OpenMP::OpenMP_CXX" IN_LIST KINERR_LINKED)
  set(KINERR_USES_OPENMP ON)
else()
  set(KINERR_USES_OPENMP OFF)
endif()

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/kinerrConfig.cmake.in
  ${PROJECT_BINARY_DIR}/kinerrConfig.cmake INSTALL_DESTINATION ${KINERR_INSTALL_CMAKEDIR})
# 0.x releases may break the API between minor versions.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/kinerrConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/kinerrConfig.cmake ${PROJECT_BINARY_DIR}/kinerrConfigVersion.cmake
        DESTINATION ${KINERR_INSTALL_CMAKEDIR})
