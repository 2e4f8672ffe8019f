# A new CFAR variant from shipped policies, and a new estimator policy in a few lines.
add_executable(custom_cfar custom_cfar.cpp)
target_link_libraries(custom_cfar PRIVATE radar_extract::radar_extract fmt::fmt
                                          radar_extract_warnings)
add_test(NAME custom_cfar COMMAND custom_cfar)
set_tests_properties(custom_cfar PROPERTIES LABELS "cfar")
