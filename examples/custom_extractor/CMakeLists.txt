add_executable(custom_extractor custom_extractor.cpp)
target_link_libraries(custom_extractor PRIVATE radar_extract::radar_extract fmt::fmt radar_extract_warnings
                                               radar_extract_eigen_solvers)
add_test(NAME custom_extractor COMMAND custom_extractor)
