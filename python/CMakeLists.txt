# The Python package `kinerr`: the compiled module kinerr._core (pybind11) plus the pure-Python
# files, assembled in BUILD/python/kinerr so that PYTHONPATH=BUILD/python imports it.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 2.10 CONFIG REQUIRED)

set(KINERR_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/kinerr)

# NO_EXTRAS: no link-time optimisation of the bindings (the numerics live in libkinerr).
pybind11_add_module(_core MODULE NO_EXTRAS
  src/module.cpp
  src/errors.cpp
  src/families.cpp
  src/se2.cpp
  src/grid.cpp
  src/fourier.cpp
  src/sampling.cpp
  src/run.cpp
  src/results.cpp
  src/spatial.cpp
  src/sweep.cpp
  src/allocate.cpp
)
target_link_libraries(_core PRIVATE kinerr::app yaml-cpp)
target_compile_definitions(_core PRIVATE KINERR_VERSION="${PROJECT_VERSION}")
set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${KINERR_PYTHON_PACKAGE_DIR})
if(KINERR_IS_TOP_LEVEL)
  target_compile_options(_core PRIVATE -Wall -Wextra $<$<BOOL:${KINERR_WARNINGS_AS_ERRORS}>:-Werror>)
endif()

foreach(file __init__.py config.py config_spatial.py results.py spatial.py sweeps.py plotting.py
             allocate.py _core.pyi py.typed)
  configure_file(kinerr/${file} ${KINERR_PYTHON_PACKAGE_DIR}/${file} COPYONLY)
endforeach()

# `cmake --install`: the package into PREFIX/KINERR_PYTHON_INSTALL_DIR/kinerr. The default,
# lib/python3.X/dist-packages, is on the sys.path of Debian's /usr/bin/python3 for the prefixes
# /usr/local (the default) and /usr, so `import kinerr` needs no PYTHONPATH there.
set(KINERR_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where `cmake --install` puts the Python package kinerr, relative to the prefix")
if(KINERR_INSTALL)
  install(TARGETS _core LIBRARY DESTINATION ${KINERR_PYTHON_INSTALL_DIR}/kinerr COMPONENT python)
  install(FILES kinerr/__init__.py kinerr/config.py kinerr/config_spatial.py kinerr/results.py
                kinerr/spatial.py kinerr/sweeps.py kinerr/plotting.py kinerr/allocate.py
                kinerr/_core.pyi kinerr/py.typed
          DESTINATION ${KINERR_PYTHON_INSTALL_DIR}/kinerr COMPONENT python)
endif()

if(KINERR_BUILD_TESTS)
  set(KINERR_PYTHON_TEST_ENV
    "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}"
    "KINERR_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "MPLBACKEND=Agg"
    "PYTHONDONTWRITEBYTECODE=1")
  if(TARGET kinerr_cli)
    # The tests comparing Python with the CLI fail (rather than skip) without it.
    list(APPEND KINERR_PYTHON_TEST_ENV "KINERR_CLI=$<TARGET_FILE:kinerr_cli>")
  endif()
  file(GLOB KINERR_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test_file IN LISTS KINERR_PYTHON_TESTS)
    get_filename_component(name ${test_file} NAME_WE)
    add_test(NAME python_${name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python_${name} PROPERTIES ENVIRONMENT "${KINERR_PYTHON_TEST_ENV}"
                         TIMEOUT 300)
  endforeach()
  if(KINERR_INSTALL)
    # Installs the python component into a temporary prefix and imports it from a clean
    # environment (env -i), outside the source and build trees.
    add_test(NAME python_install_import
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_import.sh ${CMAKE_COMMAND}
                     ${PROJECT_BINARY_DIR} ${KINERR_PYTHON_INSTALL_DIR} ${Python3_EXECUTABLE})
    set_tests_properties(python_install_import PROPERTIES TIMEOUT 300)
  endif()
  # The notebook, executed as a user would (skipped, with the reason, without nbconvert).
  add_test(NAME python_notebook_tour
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_notebook.sh
                   ${CMAKE_CURRENT_SOURCE_DIR}/examples/kinerr-tour.ipynb
                   ${CMAKE_CURRENT_BINARY_DIR}/notebook)
  set_tests_properties(python_notebook_tour PROPERTIES ENVIRONMENT "${KINERR_PYTHON_TEST_ENV}"
                       TIMEOUT 300 SKIP_RETURN_CODE 77)
  add_test(NAME python_example_paper_figure2
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/examples/paper_figure2.py
                   --out ${CMAKE_CURRENT_BINARY_DIR}/paper_figure2.png
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_example_paper_figure2 PROPERTIES
                       ENVIRONMENT "${KINERR_PYTHON_TEST_ENV}" TIMEOUT 300)
endif()
