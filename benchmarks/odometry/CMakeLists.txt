if(NOT TARGET radar_extract::odometry)
  return()
endif()
# One registration of ~1000 points against its sub-map; association vs brute force.
add_executable(odometry_benchmark odometry_benchmark.cpp)
target_link_libraries(odometry_benchmark PRIVATE radar_extract::odometry benchmark::benchmark
                                                 radar_extract_warnings)
