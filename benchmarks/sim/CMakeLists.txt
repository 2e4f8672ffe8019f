add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE radar_extract::radar_extract benchmark::benchmark fmt::fmt
                                        radar_extract_warnings)
