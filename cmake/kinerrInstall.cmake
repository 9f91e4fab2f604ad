# `cmake --install`: headers, the libraries, the CLI (if built) and a CMake package
# (kinerrConfig.cmake, kinerrConfigVersion.cmake, exported targets kinerr::kinerr in
# kinerrTargets.cmake and kinerr::app in kinerrAppTargets.cmake) under LIBDIR/cmake/kinerr, so
# that other projects can `find_package(kinerr)`. Two export sets, so that a consumer of the
# numerics loads (and finds the dependencies of) kinerr::kinerr alone.
include(CMakePackageConfigHelpers)

set(KINERR_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/kinerr)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/kinerr DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp")
foreach(target_and_set IN ITEMS "kinerr;kinerrTargets" "kinerr_app;kinerrAppTargets")
  list(GET target_and_set 0 target)
  list(GET target_and_set 1 export_set)
  install(TARGETS ${target} EXPORT ${export_set}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()
if(TARGET kinerr_cli)
  install(TARGETS kinerr_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(EXPORT kinerrTargets NAMESPACE kinerr:: DESTINATION ${KINERR_INSTALL_CMAKEDIR})
install(EXPORT kinerrAppTargets NAMESPACE kinerr:: DESTINATION ${KINERR_INSTALL_CMAKEDIR})

# A static library does not carry its PRIVATE dependencies (libkinerr.a: Threads and, when
# enabled, OpenMP; libkinerr_app.a: yaml-cpp, Cairo, Threads): the exported targets list them as
# $<LINK_ONLY:...>, so the package must find them for consumers.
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
