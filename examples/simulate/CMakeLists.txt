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
                                             nlohmann_json::nlohmann_json radar_extract_warnings)
add_test(NAME example_sim_statistics
         COMMAND sim_statistics --dataset sim-F2-short --scans 1 --points)
set_tests_properties(example_sim_statistics PROPERTIES LABELS "sim"
                     PASS_REGULAR_EXPRESSION "within 15 %: [0-9]+ of 13")

# Issue #12 item 3: a user scene reads back at its profile's resolution.
if(TARGET extract)
  add_test(NAME consistency_scene_resolution
           COMMAND ${CMAKE_COMMAND} -DSIMULATE=$<TARGET_FILE:simulate>
                   -DEXTRACT=$<TARGET_FILE:extract> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/scene_resolution
                   -P ${PROJECT_SOURCE_DIR}/tests/consistency/scene_resolution.cmake)
  set_tests_properties(consistency_scene_resolution PROPERTIES LABELS "consistency")
endif()
