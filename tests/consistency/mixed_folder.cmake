# A folder holding an F1 and an F2 Boreas-layout sequence (issue #12 items 4 and 5): every
# program resolves `--preset auto` per sequence from its own layout, and the programs agree.
# compare_extractors: paper-F1 for the F1 sequence, paper-F2 for the F2 one (it used the preset
# of whichever sorted last); extract: both presets over the 4 scans; odometry: asks for one
# sequence, naming both; and compare_extractors' points per scan equal extract's on each.
# Run as: cmake -DSIMULATE=... -DEXTRACT=... -DODOMETRY=... -DCOMPARE=... -DOUT=dir -P mixed_folder.cmake
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
function(run _name _expect_rc)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err
                  TIMEOUT 300)
  if(NOT _rc EQUAL _expect_rc)
    message(FATAL_ERROR "${_name}: exit ${_rc}, expected ${_expect_rc}:\n${ARGN}\n${_out}\n${_err}")
  endif()
  set(${_name}_out "${_out}${_err}" PARENT_SCOPE)
endfunction()

foreach(_d sim-F1-short sim-F2-short)
  run(sim 0 "${SIMULATE}" --dataset ${_d} --frames 2 --out "${OUT}/data" --quiet)
endforeach()
run(compare 0 "${COMPARE}" --dataset "boreas:${OUT}/data" --extractors kstrong --preset auto
    --no-odometry --quiet --threads 1 --out "${OUT}/study")
file(READ "${OUT}/study/report.csv" _csv)
foreach(_fw F1 F2)
  set(_row "kstrong,paper-${_fw},sim-${_fw}-short-test-0,")
  if(NOT _csv MATCHES "${_row}")
    message(FATAL_ERROR "report.csv has no row '${_row}':\n${_csv}")
  endif()
  # points_mean of the sequence (the 10th column, 9th from the extractor) against extract on
  # that sequence alone.
  string(REGEX MATCH "${_row}[^\n]*" _line "${_csv}")
  string(REPLACE "," ";" _cells "${_line}")
  list(GET _cells 8 _points)
  run(extract 0 "${EXTRACT}" --extractor kstrong --preset auto --out "${OUT}/${_fw}.csv"
      "boreas:${OUT}/data/sim-${_fw}-short-test-0")
  string(REGEX MATCH "kstrong \\(paper-${_fw}\\): 2 scan\\(s\\), ([0-9]+) points" _m "${extract_out}")
  if(NOT _m)
    message(FATAL_ERROR "extract on the ${_fw} sequence: ${extract_out}")
  endif()
  math(EXPR _twice "${CMAKE_MATCH_1}")
  # compare_extractors prints the mean with 2 decimals: total / 2 scans exactly.
  math(EXPR _int "${_twice} / 2")
  math(EXPR _half "${_twice} % 2")
  if(_half)
    set(_mean "${_int}.50")
  else()
    set(_mean "${_int}.00")
  endif()
  if(NOT _points STREQUAL _mean)
    message(FATAL_ERROR "${_fw}: compare_extractors counts ${_points}, extract ${_mean} per scan")
  endif()
  message(STATUS "${_fw}: paper-${_fw}, ${_points} points per scan in compare_extractors and extract")
endforeach()
run(extract_all 0 "${EXTRACT}" --extractor kstrong --preset auto --out "${OUT}/all.csv"
    "boreas:${OUT}/data")
if(NOT extract_all_out MATCHES "kstrong \\(paper-F1, paper-F2\\): 4 scan\\(s\\)")
  message(FATAL_ERROR "extract on the folder: ${extract_all_out}")
endif()
run(odometry 2 "${ODOMETRY}" --dataset "boreas:${OUT}/data" --extractor kstrong --out "${OUT}/o.tum")
if(NOT odometry_out MATCHES "holds 2 sequences \\(sim-F1-short-test-0, sim-F2-short-test-0\\); name one")
  message(FATAL_ERROR "odometry on the folder: ${odometry_out}")
endif()
message(STATUS "extract: paper-F1, paper-F2 over 4 scans; odometry asks for one of the 2 sequences")
