cmake_minimum_required(VERSION 3.21...3.29)

# The version lives in one place: include/radar_extract/version.hpp.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/include/radar_extract/version.hpp" _radar_extract_version_lines
     REGEX "#define RADAR_EXTRACT_VERSION_(MAJOR|MINOR|PATCH) ")
foreach(_part MAJOR MINOR PATCH)
  string(REGEX MATCH "RADAR_EXTRACT_VERSION_${_part} ([0-9]+)" _ "${_radar_extract_version_lines}")
  set(_radar_extract_${_part} "${CMAKE_MATCH_1}")
endforeach()

project(radar_extract
  VERSION ${_radar_extract_MAJOR}.${_radar_extract_MINOR}.${_radar_extract_PATCH}
  DESCRIPTION "Point-cloud extractors and continuous-time ICP odometry for spinning FMCW radar"
  LANGUAGES CXX)

option(RADAR_EXTRACT_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(RADAR_EXTRACT_BUILD_EXAMPLES "Build the example programs" ${PROJECT_IS_TOP_LEVEL})
option(RADAR_EXTRACT_BUILD_BENCHMARKS "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(RADAR_EXTRACT_BUILD_FUZZERS "Build the libFuzzer targets (clang only)" OFF)
option(RADAR_EXTRACT_WERROR "Treat warnings as errors on the project's own targets" ${PROJECT_IS_TOP_LEVEL})
option(RADAR_EXTRACT_INSTALL "Generate install rules" ON)
# Skipped with a message when Python 3 headers or pybind11 are missing (python/CMakeLists.txt).
option(RADAR_EXTRACT_BUILD_PYTHON "Build the Python module radar_extract (pybind11)" ${PROJECT_IS_TOP_LEVEL})

include(GNUInstallDirs)

# ---- dependencies ---------------------------------------------------------------------------
if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
endif()
if(NOT TARGET xsimd)
  find_package(xsimd 8 REQUIRED)
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/radar_extract_xsimd_fixup.cmake)
if(NOT TARGET PNG::PNG)
  find_package(PNG QUIET)
endif()
if(NOT TARGET Ceres::ceres)
  find_package(Ceres 2.1 QUIET)
endif()

# ---- library targets (header-only) ----------------------------------------------------------
add_library(radar_extract INTERFACE)
add_library(radar_extract::radar_extract ALIAS radar_extract)
target_compile_features(radar_extract INTERFACE cxx_std_20)
target_include_directories(radar_extract INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# 'xsimd', not 'xsimd::xsimd': the installed xsimd package exports the plain name only.
target_link_libraries(radar_extract INTERFACE Eigen3::Eigen xsimd)

set(_radar_extract_exported radar_extract)
# radar_extract_component(<name> <dependency target>): the INTERFACE target
# radar_extract::<name> = the core + <dependency>, exported when the dependency was found.
function(radar_extract_component name dependency)
  if(TARGET ${dependency})
    add_library(radar_extract_${name} INTERFACE)
    add_library(radar_extract::${name} ALIAS radar_extract_${name})
    set_target_properties(radar_extract_${name} PROPERTIES EXPORT_NAME ${name})
    target_link_libraries(radar_extract_${name} INTERFACE radar_extract ${dependency})
    set(_radar_extract_exported ${_radar_extract_exported} radar_extract_${name} PARENT_SCOPE)
  else()
    message(STATUS "radar_extract: ${dependency} not found, radar_extract::${name} is not available")
  endif()
endfunction()
radar_extract_component(io PNG::PNG)
radar_extract_component(odometry Ceres::ceres)

# ---- the project's own targets ---------------------------------------------------------------
if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_CXX_EXTENSIONS OFF)
  include(cmake/radar_extract_warnings.cmake)
  include(cmake/radar_extract_compiled.cmake)
  include(cmake/radar_extract_code_fingerprint.cmake)
  include(cmake/radar_extract_subfolders.cmake)
  if(RADAR_EXTRACT_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
  endif()
  if(RADAR_EXTRACT_BUILD_EXAMPLES)
    add_subdirectory(examples)
  endif()
  if(RADAR_EXTRACT_BUILD_BENCHMARKS)
    add_subdirectory(benchmarks)
  endif()
  if(RADAR_EXTRACT_BUILD_FUZZERS AND EXISTS ${PROJECT_SOURCE_DIR}/tests/fuzz/CMakeLists.txt)
    add_subdirectory(tests/fuzz)
  endif()
endif()
if(RADAR_EXTRACT_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# ---- package: install tree and build tree ----------------------------------------------------
if(RADAR_EXTRACT_INSTALL)
  include(CMakePackageConfigHelpers)
  set(RADAR_EXTRACT_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/radar_extract)
  install(TARGETS ${_radar_extract_exported} EXPORT radar_extract-targets)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT radar_extract-targets NAMESPACE radar_extract:: DESTINATION ${RADAR_EXTRACT_CMAKE_DIR})
  configure_package_config_file(cmake/radar_extract-config.cmake.in
    ${PROJECT_BINARY_DIR}/radar_extract-config.cmake INSTALL_DESTINATION ${RADAR_EXTRACT_CMAKE_DIR})
  # 0.x: a minor bump may break the API.
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/radar_extract-config-version.cmake
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES ${PROJECT_BINARY_DIR}/radar_extract-config.cmake
                ${PROJECT_BINARY_DIR}/radar_extract-config-version.cmake
                cmake/radar_extract_xsimd_fixup.cmake
          DESTINATION ${RADAR_EXTRACT_CMAKE_DIR})
  configure_file(cmake/radar_extract_xsimd_fixup.cmake
                 ${PROJECT_BINARY_DIR}/radar_extract_xsimd_fixup.cmake COPYONLY)
  export(EXPORT radar_extract-targets NAMESPACE radar_extract::
         FILE ${PROJECT_BINARY_DIR}/radar_extract-targets.cmake)
endif()
