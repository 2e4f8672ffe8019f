# A user scene written by `simulate` reads back at its profile's resolution (issue #12 item 3):
# without "start_us" the drive starts on the profile's side of the Boreas firmware date; an
# explicit start on the wrong side is refused before anything misleading is written.
# Run as: cmake -DSIMULATE=... -DEXTRACT=... -DOUT=dir -P scene_resolution.cmake
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
set(_walls "\"walls\": [{\"a\": [-40, 8], \"b\": [40, 8]}, {\"a\": [-40, -8], \"b\": [40, -8]}]")
set(_drive "\"segments\": [{\"duration_s\": 1, \"forward_mps\": 8}]")
file(WRITE "${OUT}/street.json" "{${_walls}, \"drive\": {${_drive}}}\n")
file(WRITE "${OUT}/early.json"
     "{${_walls}, \"drive\": {\"start_us\": 1620000000000000, ${_drive}}}\n")

foreach(_profile F1 F2)
  execute_process(COMMAND "${SIMULATE}" --scene "${OUT}/street.json" --profile ${_profile}
                          --frames 2 --check --quiet --out "${OUT}/${_profile}"
                  RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err TIMEOUT 300)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "simulate --profile ${_profile} failed: ${_out}${_err}")
  endif()
  execute_process(COMMAND "${EXTRACT}" --extractor kstrong --preset auto
                          --out "${OUT}/${_profile}.csv" "boreas:${OUT}/${_profile}/street"
                  RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err TIMEOUT 300)
  if(NOT _rc EQUAL 0 OR NOT _out MATCHES "kstrong \\(paper-${_profile}\\): 2 scan")
    message(FATAL_ERROR "the ${_profile} scene does not read back as ${_profile}: ${_out}${_err}")
  endif()
  message(STATUS "${_profile} scene reads back as paper-${_profile}")
endforeach()

execute_process(COMMAND "${SIMULATE}" --scene "${OUT}/early.json" --profile F2 --frames 2 --quiet
                        --out "${OUT}/early"
                RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err TIMEOUT 300)
if(_rc EQUAL 0 OR NOT _err MATCHES "a reader of this folder infers 0.0596 m/bin")
  message(FATAL_ERROR "an F2 scene dated before the upgrade was not refused: ${_rc} ${_out}${_err}")
endif()
message(STATUS "refused: ${_err}")
