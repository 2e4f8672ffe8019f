# The same simulated scans through the programs a user chains (issue #12): built in
# (`odometry --dataset sim-...`), written by `simulate` (its default sequence, the first testing
# one, as odometry's) and read back through `boreas:`, and `extract` on the same folder. They
# must agree on the preset, the resolution, the trajectory (byte for byte), the points per scan
# (extract's count is odometry's "extracted" count) and, with -DKITTI=ON, the KITTI figure that
# odometry prints and `evaluate --format boreas --json` computes from the files it wrote.
# Run as: cmake -DSIMULATE=... -DODOMETRY=... -DEXTRACT=... -DEVALUATE=... -DDATASET=sim-F2-short
#              -DPRESET=paper-F2 -DOUT=dir [-DFRAMES=N] [-DKITTI=ON] -P programs.cmake
foreach(_v SIMULATE ODOMETRY EXTRACT EVALUATE DATASET PRESET OUT)
  if(NOT DEFINED ${_v})
    message(FATAL_ERROR "programs.cmake: -D${_v}= is required")
  endif()
endforeach()
if(NOT DEFINED FRAMES)
  set(FRAMES 8)
endif()
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")

function(run_checked _name)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err
                  TIMEOUT 300)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "${_name} failed (${_rc}):\n${ARGN}\n${_out}\n${_err}")
  endif()
  set(${_name}_out "${_out}" PARENT_SCOPE)
endfunction()

# The first match group of `_regex` in both outputs: present and equal.
function(agree _what _regex _a _b)
  string(REGEX MATCH "${_regex}" _m1 "${_a}")
  set(_x "${CMAKE_MATCH_1}")
  string(REGEX MATCH "${_regex}" _m2 "${_b}")
  set(_y "${CMAKE_MATCH_1}")
  if(_x STREQUAL "" OR NOT _x STREQUAL _y)
    message(FATAL_ERROR "${_what}: '${_x}' against '${_y}'\n${_a}\n${_b}")
  endif()
  message(STATUS "agree on ${_what}: ${_x}")
  set(agreed "${_x}" PARENT_SCOPE)
endfunction()

# The dataset's default sequence is the first testing one, for simulate and odometry alike.
run_checked(sim "${SIMULATE}" --dataset ${DATASET} --frames ${FRAMES} --out "${OUT}" --quiet)
set(_seq "${OUT}/${DATASET}-test-0")
if(NOT IS_DIRECTORY "${_seq}/radar")
  message(FATAL_ERROR "simulate did not write ${_seq} (the default sequence)")
endif()

set(_common --extractor kstrong --preset auto --quiet --param sim.max_frames=${FRAMES})
run_checked(builtin "${ODOMETRY}" --dataset ${DATASET} ${_common} --out "${OUT}/builtin.tum")
run_checked(disk "${ODOMETRY}" --dataset "boreas:${_seq}" ${_common} --out "${OUT}/disk.tum"
            --format tum)
run_checked(disk_boreas "${ODOMETRY}" --dataset "boreas:${_seq}" ${_common}
            --out "${OUT}/disk.boreas" --format boreas)
run_checked(named "${ODOMETRY}" --dataset ${DATASET}/${DATASET}-test-0 ${_common}
            --out "${OUT}/named.tum")
run_checked(extract "${EXTRACT}" --extractor kstrong --preset auto --out "${OUT}/points.csv"
            "boreas:${_seq}")

agree("preset (built in, boreas:)" "with kstrong \\(([a-zA-Z0-9-]+)\\)" "${builtin_out}"
      "${disk_out}")
if(NOT agreed STREQUAL PRESET)
  message(FATAL_ERROR "--preset auto gave ${agreed}, expected ${PRESET}")
endif()
agree("preset (odometry, extract)" "kstrong \\(([a-zA-Z0-9-]+)\\)" "${disk_out}" "${extract_out}")
agree("layout" "([0-9]+ bins at [0-9.]+ m/bin)" "${builtin_out}" "${disk_out}")
agree("sequence (default, named)" "odometry: ([^ ]+) with" "${builtin_out}" "${named_out}")
agree("points per scan (built in, boreas:)" "points per scan: ([0-9.]+ extracted[^\n]*)"
      "${builtin_out}" "${disk_out}")
agree("points per scan (odometry, extract)" "([0-9]+\\.[0-9]) (extracted|per scan)"
      "${disk_out}" "${extract_out}")
foreach(_other disk named)
  file(READ "${OUT}/builtin.tum" _t1)
  file(READ "${OUT}/${_other}.tum" _t2)
  if(NOT _t1 STREQUAL _t2)
    message(FATAL_ERROR "built-in and ${_other} trajectories differ (${OUT}/builtin.tum)")
  endif()
endforeach()
message(STATUS "agree: byte-identical trajectories (built in, named, boreas:)")

if(KITTI)
  agree("KITTI (built in, boreas:)" "KITTI translational error: ([0-9.]+) %" "${builtin_out}"
        "${disk_out}")
  set(_odo "${agreed}")
  # evaluate checks the figure odometry printed (3 decimals of %, so +-5e-6 as a ratio, plus
  # pyboreas' double metric against the devkit's float mix).
  string(REGEX MATCH "^([0-9]+)\\.([0-9]+)$" _m "${_odo}")
  set(_int "00${CMAKE_MATCH_1}")
  string(LENGTH "${_int}" _n)
  math(EXPR _n "${_n} - 2")
  string(SUBSTRING "${_int}" ${_n} 2 _int2)
  set(_ratio "0.${_int2}${CMAKE_MATCH_2}")
  run_checked(ev "${EVALUATE}" --gt "${_seq}/applanix/radar_poses.csv" --est "${OUT}/disk.boreas"
              --format boreas --json --expect-t ${_ratio} --tolerance 6e-6)
  message(STATUS "agree: KITTI ${_odo} % (odometry) and evaluate --format boreas: ${ev_out}")
endif()
