if(NOT TARGET radar_extract::io OR NOT TARGET radar_extract::odometry)
  message(STATUS "odometry example: needs radar_extract::io and radar_extract::odometry, skipped")
  return()
endif()
# One extractor + the continuous-time ICP over Oxford, Boreas or a built-in simulated dataset.
add_executable(odometry odometry.cpp)
target_link_libraries(odometry PRIVATE radar_extract::io radar_extract::odometry CLI11::CLI11
                                       fmt::fmt radar_extract_warnings)

# Short run: 40 scans (~100 m) of sim-F2 with K-strongest; must print the KITTI-style errors.
add_test(NAME odometry_sim_short
         COMMAND odometry --dataset sim-F2-short --extractor kstrong --preset paper-F2
                 --out "${CMAKE_CURRENT_BINARY_DIR}/sim_short.tum" --format tum
                 --plot "${CMAKE_CURRENT_BINARY_DIR}/sim_short.svg" --param sim.max_frames=40)
set_tests_properties(odometry_sim_short PROPERTIES LABELS "odometry" TIMEOUT 600
                     PASS_REGULAR_EXPRESSION "frame-to-frame error")

