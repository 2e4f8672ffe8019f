# Programs may use fmt, CLI11 and nlohmann-json (Debian packages), never the library itself.
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

# examples/common/program.hpp: the options and main wrapper every program shares.
include_directories(${CMAKE_CURRENT_SOURCE_DIR}/common)

# Every sub-folder with a CMakeLists.txt is one program (or a small group of them).
radar_extract_add_subfolders()

# The reliability suite runs these programs (tests/reliability).
if(RADAR_EXTRACT_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/reliability ${CMAKE_BINARY_DIR}/tests/reliability)
endif()
