# One doctest binary per layer (tests/<layer>/**/*.cpp), so each layer builds on its own;
# doctest_discover_tests registers every TEST_CASE with ctest.
find_package(doctest REQUIRED)
include(doctest)
find_package(fmt QUIET)
find_package(nlohmann_json QUIET)

# Real data lives beside the checkout; tests skip with a message when it is absent.
set(RADAR_EXTRACT_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Default location of the shared real-data folder (RADAR_EXTRACT_DATA overrides at run time)")

# Optimised builds compile the test binaries at -O1 instead of the build type's -O3: a third
# to a half less compile time, the same run time of the doctest binaries (docs/design.md,
# "CI"). The programs, benchmarks and the Python module keep the build type's flags, so the
# library's headers are still built and run at -O3 (tests/reliability, the odometry and study
# programs).
set(RADAR_EXTRACT_TEST_OPTIMIZATION "-O1" CACHE STRING
    "Optimisation flag of the test binaries in Release/RelWithDebInfo builds (empty: the build type's)")
set(_test_optimization $<$<CONFIG:Release,RelWithDebInfo>:${RADAR_EXTRACT_TEST_OPTIMIZATION}>)

add_library(radar_extract_test_main OBJECT main.cpp)
target_link_libraries(radar_extract_test_main PUBLIC doctest::doctest)
target_compile_options(radar_extract_test_main PRIVATE ${_test_optimization})

function(radar_extract_add_test_layer layer)
  file(GLOB_RECURSE _sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp")
  if(NOT _sources)
    return()
  endif()
  set(_target radar_extract_${layer}_tests)
  add_executable(${_target} ${_sources})
  target_include_directories(${_target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${_target} PRIVATE radar_extract_test_main radar_extract::radar_extract
                                           radar_extract_warnings ${ARGN})
  target_compile_options(${_target} PRIVATE ${_test_optimization})
  target_compile_definitions(${_target} PRIVATE
    RADAR_EXTRACT_DEFAULT_DATA_DIR="${RADAR_EXTRACT_DATA_DIR}"
    RADAR_EXTRACT_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/output)
  # The odometry and consistency cases run whole sequences (minutes under ASan+UBSan): a high
  # COST makes ctest start them first, so `ctest -j` overlaps them with the many short ones.
  set(_cost 0)
  if(layer STREQUAL "odometry" OR layer STREQUAL "consistency")
    set(_cost 1000)
  endif()
  doctest_discover_tests(${_target} TEST_PREFIX "${layer}: "
                         PROPERTIES LABELS "${layer}" COST ${_cost})
endfunction()

set(_common_libs)
if(TARGET radar_extract::io)
  list(APPEND _common_libs radar_extract::io)
endif()
if(TARGET fmt::fmt)
  list(APPEND _common_libs fmt::fmt)
endif()
if(TARGET nlohmann_json::nlohmann_json)
  list(APPEND _common_libs nlohmann_json::nlohmann_json)
endif()

radar_extract_add_test_layer(vocabulary ${_common_libs})
radar_extract_add_test_layer(io ${_common_libs})
radar_extract_add_test_layer(cfar ${_common_libs})
radar_extract_add_test_layer(extractors ${_common_libs} radar_extract_builtin_registry)
radar_extract_add_test_layer(sim ${_common_libs} radar_extract_builtin_registry)
radar_extract_add_test_layer(eval ${_common_libs})
if(TARGET radar_extract::odometry)
  radar_extract_add_test_layer(odometry ${_common_libs} radar_extract::odometry
                               radar_extract_builtin_registry radar_extract_eigen_solvers
                               radar_extract_ct_icp)
  # The same scans through every program path and file format (issue #12).
  radar_extract_add_test_layer(consistency ${_common_libs} radar_extract::odometry
                               radar_extract_builtin_registry radar_extract_eigen_solvers
                               radar_extract_ct_icp)
endif()

# The authors' code computes with OpenCV; tests/oracle checks the library's reimplementations
# of those numerics against OpenCV itself on the same inputs. Tests only: the library does not
# depend on OpenCV.
find_package(OpenCV QUIET COMPONENTS core)
if(OpenCV_FOUND)
  add_executable(radar_extract_oracle_tests ${CMAKE_CURRENT_SOURCE_DIR}/oracle/opencv_numerics.cpp)
  target_include_directories(radar_extract_oracle_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(radar_extract_oracle_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(radar_extract_oracle_tests PRIVATE radar_extract_test_main
                        radar_extract::radar_extract radar_extract_warnings opencv_core)
  target_compile_options(radar_extract_oracle_tests PRIVATE ${_test_optimization})
  doctest_discover_tests(radar_extract_oracle_tests TEST_PREFIX "oracle: "
                         PROPERTIES LABELS "oracle")
else()
  message(STATUS "OpenCV not found: tests/oracle (the OpenCV numerics oracle) is skipped")
endif()

# Concept checks: compiling is passing.
file(GLOB _static_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/static/*.cpp")
if(_static_sources)
  add_library(radar_extract_static_checks OBJECT ${_static_sources})
  target_link_libraries(radar_extract_static_checks PRIVATE radar_extract::radar_extract
                                                            radar_extract_warnings ${_common_libs})
  target_compile_options(radar_extract_static_checks PRIVATE ${_test_optimization})
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/package/CMakeLists.txt)
  add_subdirectory(package)
endif()
