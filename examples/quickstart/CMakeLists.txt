add_executable(quickstart main.cpp)
target_link_libraries(quickstart PRIVATE radar_extract::io radar_extract_warnings)
add_test(NAME "examples: quickstart" COMMAND quickstart)
