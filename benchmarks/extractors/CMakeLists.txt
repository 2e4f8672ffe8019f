if(NOT TARGET radar_extract::io)
  message(STATUS "extractors benchmark: radar_extract::io (libpng) not available, skipped")
  return()
endif()

# One benchmark program: the plain reference ports and the data helpers live with the tests.
function(radar_extract_extractor_benchmark name)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    RADAR_EXTRACT_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  target_link_libraries(${name} PRIVATE radar_extract::io fmt::fmt radar_extract_builtin_registry
                                        radar_extract_warnings ${ARGN})
endfunction()

# K-strongest, Cen 2018/2019 and CFEAR beside their plain ports.
radar_extract_extractor_benchmark(extractors_benchmark benchmark::benchmark)
# All 52 rows (13 extractors x paper-F1/F2 x as coded/paper), each beside its plain port.
radar_extract_extractor_benchmark(all_rows_benchmark benchmark::benchmark)
# One row's instructions per scan under callgrind (needs valgrind's client header).
if(EXISTS /usr/include/valgrind/callgrind.h)
  radar_extract_extractor_benchmark(instructions_per_scan)
endif()
