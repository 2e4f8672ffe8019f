if(NOT TARGET radar_extract::io)
  message(STATUS "extractors benchmark: radar_extract::io (libpng) not available, skipped")
  return()
endif()
add_executable(extractors_benchmark extractors_benchmark.cpp)
# The plain reference ports live with the tests; the benchmark times them side by side.
target_include_directories(extractors_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(extractors_benchmark PRIVATE
  RADAR_EXTRACT_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
target_link_libraries(extractors_benchmark PRIVATE radar_extract::io benchmark::benchmark fmt::fmt
                                                   radar_extract_warnings)

# All 52 rows (13 extractors x paper-F1/F2 x as coded/paper), each beside its plain port.
add_executable(all_rows_benchmark all_rows_benchmark.cpp)
target_include_directories(all_rows_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(all_rows_benchmark PRIVATE
  RADAR_EXTRACT_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
target_link_libraries(all_rows_benchmark PRIVATE radar_extract::io benchmark::benchmark fmt::fmt
                                                 radar_extract_warnings)

# One row's instructions per scan under callgrind (needs valgrind's client header).
if(EXISTS /usr/include/valgrind/callgrind.h)
  add_executable(instructions_per_scan instructions_per_scan.cpp)
  target_include_directories(instructions_per_scan PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(instructions_per_scan PRIVATE
    RADAR_EXTRACT_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  target_link_libraries(instructions_per_scan PRIVATE radar_extract::io fmt::fmt
                                                      radar_extract_warnings)
endif()
