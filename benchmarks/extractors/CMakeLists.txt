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
