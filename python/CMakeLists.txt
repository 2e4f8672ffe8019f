# The Python module `radar_extract` (pybind11): built when Python 3 (interpreter + headers) and
# pybind11 are found, installed with the package, importable from the build tree with
# PYTHONPATH=<build>/python. The library itself stays header-only.

# A Python extension built with ASan/UBSan does not load in a plain interpreter.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  message(STATUS "radar_extract: Python module not built under sanitizers (-fsanitize in CMAKE_CXX_FLAGS)")
  return()
endif()
if(NOT TARGET radar_extract::io OR NOT TARGET radar_extract::odometry)
  message(STATUS "radar_extract: Python module needs libpng and Ceres (radar_extract::io, ::odometry); not built")
  return()
endif()

# Pin the interpreter: PATH may hold another python3 (pyenv, venv) without Debian's numpy and
# pytest; the module, its tests and CI must agree on one. Override with -DPython3_EXECUTABLE=...
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the radar_extract module")
endif()
find_package(Python3 3.8 COMPONENTS Interpreter Development.Module QUIET)
if(NOT Python3_FOUND)
  message(STATUS "radar_extract: Python 3 interpreter and headers (python3-dev) not found; Python module not built")
  return()
endif()
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "radar_extract: pybind11 (pybind11-dev) not found; Python module not built")
  return()
endif()
message(STATUS "radar_extract: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}), pybind11 ${pybind11_VERSION}")

# One translation unit per area, so they build in parallel and recompile alone.
pybind11_add_module(radar_extract_python MODULE NO_EXTRAS
  src/module.cpp src/scan.cpp src/extract.cpp src/odometry.cpp src/eval.cpp src/sim.cpp
  src/benchmark.cpp)
set_target_properties(radar_extract_python PROPERTIES
  OUTPUT_NAME radar_extract
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(radar_extract_python PRIVATE radar_extract::io radar_extract::odometry)
# The static libraries linked in (the project's compiled solvers, Ceres) keep their symbols to
# themselves: the module exports PyInit_radar_extract and a few weak std template instances
# (16 symbols), so it cannot clash with another extension that links other versions of them.
# glog is a shared library here and is not affected.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  target_link_options(radar_extract_python PRIVATE "LINKER:--exclude-libs,ALL")
endif()
if(TARGET radar_extract_warnings)
  target_link_libraries(radar_extract_python PRIVATE radar_extract_warnings)
endif()
if(TARGET radar_extract_eigen_solvers)  # the project's own build (cmake/radar_extract_compiled.cmake)
  target_link_libraries(radar_extract_python PRIVATE radar_extract_eigen_solvers radar_extract_ct_icp)
endif()

if(RADAR_EXTRACT_INSTALL)
  # Debian's interpreters look in <prefix>/lib/pythonX.Y/dist-packages, others in site-packages.
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sys; print('dist-packages' if any(p.endswith('dist-packages') for p in sys.path) else 'site-packages')"
                  OUTPUT_VARIABLE _radar_extract_site OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(RADAR_EXTRACT_PYTHON_INSTALL_DIR
      "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${_radar_extract_site}"
      CACHE STRING "Where the Python module is installed, relative to the prefix")
  install(TARGETS radar_extract_python LIBRARY DESTINATION ${RADAR_EXTRACT_PYTHON_INSTALL_DIR})
endif()

# ---- tests and examples: pytest through the same interpreter --------------------------------
if(NOT PROJECT_IS_TOP_LEVEL OR NOT RADAR_EXTRACT_BUILD_TESTS)
  return()
endif()
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy, pytest"
                RESULT_VARIABLE _radar_extract_pytest_missing OUTPUT_QUIET ERROR_QUIET)
if(_radar_extract_pytest_missing)
  message(STATUS "radar_extract: ${Python3_EXECUTABLE} lacks numpy or pytest (python3-numpy, python3-pytest); Python tests not registered")
  return()
endif()

if(NOT DEFINED RADAR_EXTRACT_DATA_DIR)
  set(RADAR_EXTRACT_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data")
endif()
set(_py_out ${CMAKE_CURRENT_BINARY_DIR}/output)
file(MAKE_DIRECTORY ${_py_out})
# RADAR_EXTRACT_DATA set at ctest time wins over the configured default (conftest.py).
set(_py_env
  "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}"
  "PYTHONDONTWRITEBYTECODE=1"
  "MPLBACKEND=Agg"
  "RADAR_EXTRACT_DEFAULT_DATA=${RADAR_EXTRACT_DATA_DIR}"
  "RADAR_EXTRACT_TEST_OUTPUT=${_py_out}")
if(TARGET extract)
  list(APPEND _py_env "RADAR_EXTRACT_EXTRACT_PROGRAM=$<TARGET_FILE:extract>")
endif()
if(TARGET evaluate)
  list(APPEND _py_env "RADAR_EXTRACT_EVALUATE_PROGRAM=$<TARGET_FILE:evaluate>")
endif()
if(TARGET odometry)
  list(APPEND _py_env "RADAR_EXTRACT_ODOMETRY_PROGRAM=$<TARGET_FILE:odometry>")
endif()

# One ctest per test file. pytest exits 5 when it collects nothing, which ctest reports as a
# failure, so a renamed or emptied file cannot pass silently.
file(GLOB _py_tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/python/test_*.py)
foreach(_file IN LISTS _py_tests)
  get_filename_component(_name ${_file} NAME_WE)
  add_test(NAME "python: ${_name}"
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider -rs ${_file}
           WORKING_DIRECTORY ${_py_out})
  set_tests_properties("python: ${_name}" PROPERTIES LABELS "python" ENVIRONMENT "${_py_env}")
endforeach()

# The binding-overhead benchmark, briefly: it must run and agree with C++ point for point
# (the measurement itself: docs/performance.md, run by hand on an idle machine).
add_test(NAME "python: bench_extract (smoke)"
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/python/bench_extract.py
                 --repeats 3 --rounds 1 --extractors kstrong,ca
         WORKING_DIRECTORY ${_py_out})
set_tests_properties("python: bench_extract (smoke)" PROPERTIES LABELS "python" ENVIRONMENT "${_py_env}")

# The examples, run as users would; the plot lands in the output folder.
add_test(NAME "python: example plot_extractors"
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/plot_extractors.py
                 --out ${_py_out}/plot_extractors.png
         WORKING_DIRECTORY ${_py_out})
add_test(NAME "python: example odometry_sim"
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/odometry_sim.py
         WORKING_DIRECTORY ${_py_out})
set_tests_properties("python: example plot_extractors" "python: example odometry_sim" PROPERTIES
  LABELS "python" ENVIRONMENT "${_py_env}")
set_tests_properties("python: example plot_extractors" PROPERTIES
  PASS_REGULAR_EXPRESSION "wrote .*plot_extractors.png")
set_tests_properties("python: example odometry_sim" PROPERTIES
  PASS_REGULAR_EXPRESSION "KITTI translational error: [0-9.]+ %")

# The installed module imports from the package's private prefix (tests/package's fixture).
if(TARGET radar_extract_python AND RADAR_EXTRACT_INSTALL AND EXISTS ${PROJECT_SOURCE_DIR}/tests/package/CMakeLists.txt)
  add_test(NAME "python: installed module"
           COMMAND ${Python3_EXECUTABLE} -c "import radar_extract as rx, sys; assert rx.__file__.startswith(sys.argv[1]), rx.__file__; assert len(rx.extractors()) == 13; print('imported', rx.__file__)"
                   ${PROJECT_BINARY_DIR}/tests/package/installed_prefix
           WORKING_DIRECTORY ${_py_out})
  set_tests_properties("python: installed module" PROPERTIES
    LABELS "python;package" FIXTURES_REQUIRED radar_extract_installed
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/tests/package/installed_prefix/${RADAR_EXTRACT_PYTHON_INSTALL_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()
