# The reliability suite: careless and hostile invocations of the seven programs (cases.py),
# each checked for exit code, message and byte-identical inputs (run_reliability.py).
# One ctest entry per program. Labelled "long": it runs the Release programs (the sanitizer
# build's CI pass leaves it out; run it there by hand with --bin pointing at that build).
find_program(RADAR_EXTRACT_PYTHON3 NAMES python3 PATHS /usr/bin)
if(NOT RADAR_EXTRACT_PYTHON3)
  message(STATUS "reliability suite: python3 not found, skipped")
  return()
endif()
set(_programs extract cfar_curves render_scan evaluate simulate compare_extractors)
if(TARGET radar_extract::odometry)
  list(APPEND _programs odometry)
endif()
foreach(_program IN LISTS _programs)
  if(NOT TARGET ${_program})
    continue()
  endif()
  add_test(NAME reliability_${_program}
           COMMAND ${RADAR_EXTRACT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/run_reliability.py
                   --bin ${CMAKE_BINARY_DIR}/examples --data ${RADAR_EXTRACT_DATA_DIR}
                   --program ${_program})
  set_tests_properties(reliability_${_program} PROPERTIES LABELS "reliability;long" TIMEOUT 300)
endforeach()
