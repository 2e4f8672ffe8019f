if(NOT TARGET radar_extract::io)
  message(STATUS "render_scan: radar_extract::io (libpng) not available, skipped")
  return()
endif()
add_executable(render_scan render_scan.cpp)
target_link_libraries(render_scan PRIVATE radar_extract::io CLI11::CLI11 fmt::fmt radar_extract_warnings)

# Renders one real Oxford scan when the shared data is present, and checks the output exists.
set(_render_scan_data "${PROJECT_SOURCE_DIR}/../shared/data/oxford_tiny/radar/1547131046353776.png")
if(EXISTS "${_render_scan_data}")
  add_test(NAME render_scan_oxford
           COMMAND render_scan "${_render_scan_data}" --out "${CMAKE_CURRENT_BINARY_DIR}/oxford.png"
                   --extent 60 --mpp 0.2 --check)
endif()
