# CFAR detectors vs the plain as-coded reference port, side by side in one run.
add_executable(radar_extract_cfar_bench cfar_bench.cpp)
target_include_directories(radar_extract_cfar_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(radar_extract_cfar_bench PRIVATE radar_extract::io benchmark::benchmark
                                                       fmt::fmt radar_extract_warnings)
target_compile_definitions(radar_extract_cfar_bench PRIVATE
  RADAR_EXTRACT_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
