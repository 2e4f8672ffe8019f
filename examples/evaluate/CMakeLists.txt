if(NOT TARGET radar_extract::io)
  message(STATUS "evaluate: radar_extract::io not available, skipped")
  return()
endif()
add_executable(evaluate evaluate.cpp)
target_link_libraries(evaluate PRIVATE radar_extract::io CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json
                      radar_extract_warnings)

# Runs on the KITTI devkit reference outputs when the shared data is present and checks the
# printed numbers against what the original devkit printed (stats.txt, 6 decimals).
if(DEFINED RADAR_EXTRACT_DATA_DIR)
  set(_eval_data "${RADAR_EXTRACT_DATA_DIR}/kitti_reference")
else()
  set(_eval_data "${PROJECT_SOURCE_DIR}/../shared/data/kitti_reference")
endif()
if(EXISTS "${_eval_data}/ground_truth/poses/09.txt")
  # devkit stats: leo09 0.007780 / 0.000066 rad/m; hz1_09 0.026068 / 0.000050 rad/m
  add_test(NAME evaluate_kitti_leo09
           COMMAND evaluate --gt "${_eval_data}/ground_truth/poses/09.txt"
                   --est "${_eval_data}/results/leo09/data/09.txt" --format kitti
                   --plot "${CMAKE_CURRENT_BINARY_DIR}/leo09_errors.svg"
                   --trajectory-plot "${CMAKE_CURRENT_BINARY_DIR}/leo09_path.svg"
                   --expect-t 0.007780 --expect-r 0.000066 --tolerance 5.01e-7)
  add_test(NAME evaluate_kitti_hz1_09
           COMMAND evaluate --gt "${_eval_data}/ground_truth/poses/09.txt"
                   --est "${_eval_data}/results/hz1_09/data/09.txt"
                   --expect-t 0.026068 --expect-r 0.000050 --tolerance 5.01e-7)
  # --json for scripts: the same figures (keys sorted); --planar: y-normal for the camera,
  # 0.5504 % over 958 segments as the hand-flattened poses (not 1.908 % over 710 on x-y).
  add_test(NAME evaluate_json_leo09
           COMMAND evaluate --gt "${_eval_data}/ground_truth/poses/09.txt"
                   --est "${_eval_data}/results/leo09/data/09.txt" --json)
  set_tests_properties(evaluate_json_leo09 PROPERTIES PASS_REGULAR_EXPRESSION
    "^{\"format\":\"kitti\",\"poses\":1591,\"rotation_error_deg_per_m\":0\\.00376[0-9]*,\"rotation_error_rad_per_m\":6\\.56[0-9]*e-05,\"segments\":958,\"translation_error_percent\":0\\.7779[0-9]*}\n$")
  add_test(NAME evaluate_json_planar_leo09
           COMMAND evaluate --gt "${_eval_data}/ground_truth/poses/09.txt"
                   --est "${_eval_data}/results/leo09/data/09.txt" --planar --json)
  set_tests_properties(evaluate_json_planar_leo09 PROPERTIES PASS_REGULAR_EXPRESSION
    "\"plane_normal\":\"y\",\"poses\":1591,.*\"segments\":958,\"translation_error_percent\":0\\.5504[0-9]*}")
  set_tests_properties(evaluate_kitti_leo09 evaluate_kitti_hz1_09 evaluate_json_leo09
                       evaluate_json_planar_leo09 PROPERTIES LABELS "eval")
else()
  message(STATUS "evaluate: ${_eval_data} not found, its ctest checks are not registered")
endif()
