if(NOT TARGET radar_extract::io OR NOT TARGET radar_extract::odometry)
  message(STATUS "compare_extractors: needs radar_extract::io and radar_extract::odometry, skipped")
  return()
endif()
add_executable(compare_extractors compare_extractors.cpp)
target_link_libraries(compare_extractors PRIVATE radar_extract::io radar_extract::odometry
                                                 CLI11::CLI11 fmt::fmt radar_extract_warnings)

# The whole chain on the short simulated F2 dataset (about 150 m): K-strongest through the
# odometry, the KITTI numbers printed and the report written.
add_test(NAME compare_extractors_sim_short
         COMMAND compare_extractors --dataset sim-F2-short --extractors kstrong --quiet
                 --out "${CMAKE_CURRENT_BINARY_DIR}/sim_short")
set_tests_properties(compare_extractors_sim_short PROPERTIES LABELS "eval" TIMEOUT 900
                     PASS_REGULAR_EXPRESSION "kstrong +sim-F2-short-test-0: t_err [0-9.]+ %.*wrote .*report.md")
# All 13 extractors by name, extraction only, on a few scans: runtime and point statistics.
add_test(NAME compare_extractors_all_extraction_only
         COMMAND compare_extractors --dataset sim-F1-short --max-frames 4 --no-odometry --quiet
                 --out "${CMAKE_CURRENT_BINARY_DIR}/all_extraction")
set_tests_properties(compare_extractors_all_extraction_only PROPERTIES LABELS "eval" TIMEOUT 900
                     PASS_REGULAR_EXPRESSION "cfear .*points.*wrote .*report.md")
