if(NOT TARGET radar_extract::io)
  message(STATUS "extract: radar_extract::io (libpng) not available, skipped")
  return()
endif()
add_executable(extract extract.cpp)
target_link_libraries(extract PRIVATE radar_extract::io CLI11::CLI11 fmt::fmt
                                      radar_extract_builtin_registry radar_extract_warnings)
add_executable(extract_test_tool extract_test_tool.cpp)
target_link_libraries(extract_test_tool PRIVATE radar_extract::io fmt::fmt radar_extract_warnings)

# A generated Oxford-layout scan with a wall at 20 m: every extractor must find it.
set(_dir "${CMAKE_CURRENT_BINARY_DIR}/test")
file(MAKE_DIRECTORY "${_dir}")
add_test(NAME extract_make_scan COMMAND extract_test_tool make "${_dir}/ring.png")
set_tests_properties(extract_make_scan PROPERTIES FIXTURES_SETUP extract_scan)
foreach(_name ca cago caso is vi os tm msca bfar kstrong cen2018 cen2019 cfear)
  add_test(NAME extract_${_name}
           COMMAND extract --extractor ${_name} --preset paper-F2 --out "${_dir}/${_name}.csv"
                   --image "${_dir}/${_name}.png" "${_dir}/ring.png")
  set_tests_properties(extract_${_name} PROPERTIES FIXTURES_REQUIRED extract_scan
                                                   FIXTURES_SETUP extract_csv_${_name})
  add_test(NAME extract_check_${_name}
           COMMAND extract_test_tool check "${_dir}/${_name}.csv" 20.0 40)
  set_tests_properties(extract_check_${_name} PROPERTIES FIXTURES_REQUIRED extract_csv_${_name})
endforeach()
add_test(NAME extract_params_and_ranges
         COMMAND extract --extractor kstrong --param k=2 --param z_min=0.5 --min-range 5
                 --max-range 60 --resolution 0.0432 --range-offset 0 --out "${_dir}/k2.csv"
                 "${_dir}/ring.png")
set_tests_properties(extract_params_and_ranges PROPERTIES FIXTURES_REQUIRED extract_scan)
# Errors name the bad input and list the valid choices.
add_test(NAME extract_unknown_extractor
         COMMAND extract --extractor cfar --out "${_dir}/x.csv" "${_dir}/ring.png")
set_tests_properties(extract_unknown_extractor PROPERTIES FIXTURES_REQUIRED extract_scan
  PASS_REGULAR_EXPRESSION "valid names: ca, cago, caso, is, vi, os, tm, msca, bfar, kstrong, cen2018, cen2019, cfear")
add_test(NAME extract_unknown_parameter
         COMMAND extract --extractor cfear --param radius=1 --out "${_dir}/x.csv" "${_dir}/ring.png")
set_tests_properties(extract_unknown_parameter PROPERTIES FIXTURES_REQUIRED extract_scan
  PASS_REGULAR_EXPRESSION "cfear.radius: unknown parameter; valid parameters of cfear: k, z_min, r, f")
add_test(NAME extract_bad_value
         COMMAND extract --extractor os --param k=x --out "${_dir}/x.csv" "${_dir}/ring.png")
set_tests_properties(extract_bad_value PROPERTIES FIXTURES_REQUIRED extract_scan
  PASS_REGULAR_EXPRESSION "os.k: 'x' is not a whole number")

# The real RADIATE folder through radiate:DIR (transposed 576 x 400 scans, Navtech_Polar.txt).
set(_radiate "${PROJECT_SOURCE_DIR}/../shared/data/radiate_tiny")
if(EXISTS "${_radiate}/Navtech_Polar.txt")
  add_test(NAME extract_radiate
           COMMAND extract --extractor kstrong --preset auto --out "${_dir}/radiate.csv"
                   "radiate:${_radiate}")
  set_tests_properties(extract_radiate PROPERTIES
    PASS_REGULAR_EXPRESSION "kstrong \\(defaults\\): 18 scan\\(s\\), [0-9]+ points")
endif()

# The real Oxford sequence folder, when the shared data is present.
set(_oxford "${PROJECT_SOURCE_DIR}/../shared/data/oxford_tiny")
if(EXISTS "${_oxford}/radar")
  foreach(_name cfear bfar)
    add_test(NAME extract_oxford_${_name}
             COMMAND extract --extractor ${_name} --preset paper-F1 --out "${_dir}/oxford_${_name}.csv"
                     --image "${_dir}/oxford_${_name}.png" "${_oxford}")
    set_tests_properties(extract_oxford_${_name} PROPERTIES
      PASS_REGULAR_EXPRESSION "11 scan\\(s\\), [0-9]+ points")
  endforeach()
  # Scans in parallel give the same CSV, byte for byte, as one after another.
  foreach(_threads 1 3)
    add_test(NAME extract_oxford_threads_${_threads}
             COMMAND extract --extractor os --preset auto --threads ${_threads}
                     --out "${_dir}/oxford_threads_${_threads}.csv" "${_oxford}")
    set_tests_properties(extract_oxford_threads_${_threads} PROPERTIES
      FIXTURES_SETUP extract_threads_${_threads})
  endforeach()
  add_test(NAME extract_oxford_threads_same
           COMMAND ${CMAKE_COMMAND} -E compare_files "${_dir}/oxford_threads_1.csv"
                   "${_dir}/oxford_threads_3.csv")
  set_tests_properties(extract_oxford_threads_same PROPERTIES
    FIXTURES_REQUIRED "extract_threads_1;extract_threads_3")
endif()
