add_executable(simulate main.cpp)
target_link_libraries(simulate PRIVATE radar_extract::io fmt::fmt CLI11::CLI11
                                       nlohmann_json::nlohmann_json radar_extract_warnings)
# Smoke test: two frames of the short F2 dataset, written in the Boreas layout and read back.
add_test(NAME example_simulate
         COMMAND simulate --dataset sim-F2-short --sequence 0 --frames 2 --check
                 --out ${CMAKE_CURRENT_BINARY_DIR}/out)

# The calibration measurements of docs/simulator.md (band statistics, paper-preset point counts).
add_executable(sim_statistics sim_statistics.cpp)
target_link_libraries(sim_statistics PRIVATE radar_extract::io fmt::fmt CLI11::CLI11
                                             nlohmann_json::nlohmann_json
                                             radar_extract_builtin_registry radar_extract_warnings)
add_test(NAME example_sim_statistics
         COMMAND sim_statistics --dataset sim-F2-short --scans 1 --points)
set_tests_properties(example_sim_statistics PROPERTIES LABELS "sim"
                     PASS_REGULAR_EXPRESSION "within 15 %: [0-9]+ of 13")
add_test(NAME example_sim_statistics_strongest
         COMMAND sim_statistics --dataset sim-F2-short --scans 1 --strongest)
set_tests_properties(example_sim_statistics_strongest PROPERTIES LABELS "sim"
                     PASS_REGULAR_EXPRESSION "k 20, byte >=  90: azimuths with k bins +[0-9.]+ %")
# One sequence by name (where a statistic comes from), and a clear error for an unknown one.
add_test(NAME example_sim_statistics_sequence
         COMMAND sim_statistics --dataset sim-F2 --sequence sim-F2-test-2-autumn --scans 1)
set_tests_properties(example_sim_statistics_sequence PROPERTIES LABELS "sim"
                     PASS_REGULAR_EXPRESSION "sim-F2-test-2-autumn: scan 1/1.*\\(1 scans\\)")
add_test(NAME example_sim_statistics_unknown_sequence
         COMMAND sim_statistics --dataset sim-F2 --sequence sim-F2-test-9 --scans 1)
set_tests_properties(example_sim_statistics_unknown_sequence PROPERTIES LABELS "sim"
                     PASS_REGULAR_EXPRESSION "--sequence: no testing sequence 'sim-F2-test-9' in sim-F2")

# Issue #12 item 3: a user scene reads back at its profile's resolution.
if(TARGET extract)
  add_test(NAME consistency_scene_resolution
           COMMAND ${CMAKE_COMMAND} -DSIMULATE=$<TARGET_FILE:simulate>
                   -DEXTRACT=$<TARGET_FILE:extract> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/scene_resolution
                   -P ${PROJECT_SOURCE_DIR}/tests/consistency/scene_resolution.cmake)
  set_tests_properties(consistency_scene_resolution PROPERTIES LABELS "consistency")
endif()

# Issue #12: the same scans built in, through simulate -> boreas:, named or by default, through
# odometry, extract and evaluate agree (F1 and F2 profiles; KITTI over 100 m of F2).
if(TARGET extract AND TARGET odometry AND TARGET evaluate)
  foreach(_case "F1-short;paper-F1;6;OFF" "F2-short;paper-F2;6;OFF" "F2;paper-F2;130;ON")
    list(GET _case 0 _name)
    list(GET _case 1 _preset)
    list(GET _case 2 _frames)
    list(GET _case 3 _kitti)
    add_test(NAME consistency_programs_${_name}
             COMMAND ${CMAKE_COMMAND} -DSIMULATE=$<TARGET_FILE:simulate>
                     -DODOMETRY=$<TARGET_FILE:odometry> -DEXTRACT=$<TARGET_FILE:extract>
                     -DEVALUATE=$<TARGET_FILE:evaluate> -DDATASET=sim-${_name} -DPRESET=${_preset}
                     -DFRAMES=${_frames} -DKITTI=${_kitti}
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/consistency_${_name}
                     -P ${PROJECT_SOURCE_DIR}/tests/consistency/programs.cmake)
    # The KITTI case drives 130 scans four times (~45 s): long.
    set(_labels consistency)
    if(_kitti)
      list(APPEND _labels long)
    endif()
    set_tests_properties(consistency_programs_${_name} PROPERTIES LABELS "${_labels}" TIMEOUT 600)
  endforeach()
  if(TARGET compare_extractors)
    add_test(NAME consistency_mixed_folder
             COMMAND ${CMAKE_COMMAND} -DSIMULATE=$<TARGET_FILE:simulate>
                     -DEXTRACT=$<TARGET_FILE:extract> -DODOMETRY=$<TARGET_FILE:odometry>
                     -DCOMPARE=$<TARGET_FILE:compare_extractors>
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/consistency_mixed
                     -P ${PROJECT_SOURCE_DIR}/tests/consistency/mixed_folder.cmake)
    set_tests_properties(consistency_mixed_folder PROPERTIES LABELS "consistency" TIMEOUT 600)
  endif()
endif()
