# The reliability suite: careless and hostile invocations of the ten programs (cases.py),
# each checked for exit code, message and byte-identical inputs (run_reliability.py).
# One ctest entry per program. Labelled "long": it runs the Release programs (the sanitizer
# build's CI pass leaves it out; run it there by hand with --bin pointing at that build).
find_program(RADAR_EXTRACT_PYTHON3 NAMES python3 PATHS /usr/bin)
if(NOT RADAR_EXTRACT_PYTHON3)
  message(STATUS "reliability suite: python3 not found, skipped")
  return()
endif()
set(_programs extract cfar_curves render_scan evaluate simulate compare_extractors quickstart
              custom_cfar custom_extractor)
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

# SIGTERM / SIGINT while a program writes: no staged output is left and the exit status says
# the signal (io/interrupt_cleanup.hpp). A few seconds; the sanitizer build has no programs
# (its own check of the handler is tests/io/interrupt_cleanup.cpp, forked children).
# simulate is also stopped at its publish, between and after its two renames, through an
# LD_PRELOAD shim that raises SIGTERM right after a given rename (raise_after_rename.cpp);
# extract, odometry and evaluate, right after the rename of their first output: every output
# must be new (they are published under one io::interrupt_cleanup::signals_deferred).
if(TARGET extract AND TARGET simulate)
  set(_several_outputs)
  foreach(_program IN ITEMS odometry evaluate)
    if(TARGET ${_program})
      list(APPEND _several_outputs --${_program} $<TARGET_FILE:${_program}>)
    endif()
  endforeach()
  add_library(radar_extract_raise_after_rename MODULE raise_after_rename.cpp)
  target_link_libraries(radar_extract_raise_after_rename PRIVATE radar_extract_warnings ${CMAKE_DL_LIBS})
  add_test(NAME reliability_interrupt_cleanup
           COMMAND ${RADAR_EXTRACT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_interrupt_cleanup.py
                   --extract $<TARGET_FILE:extract> --simulate $<TARGET_FILE:simulate>
                   --raise-after-rename $<TARGET_FILE:radar_extract_raise_after_rename>
                   --work ${CMAKE_CURRENT_BINARY_DIR}/interrupt_cleanup ${_several_outputs})
  set_tests_properties(reliability_interrupt_cleanup PROPERTIES LABELS "reliability" TIMEOUT 120
                       PASS_REGULAR_EXPRESSION "PASS:")
endif()
