if(NOT TARGET radar_extract::io OR NOT TARGET radar_extract::odometry)
  message(STATUS "odometry example: needs radar_extract::io and radar_extract::odometry, skipped")
  return()
endif()
# One extractor + the continuous-time ICP over Oxford, Boreas or a built-in simulated dataset.
add_executable(odometry odometry.cpp)
target_link_libraries(odometry PRIVATE radar_extract::io radar_extract::odometry CLI11::CLI11
                                       fmt::fmt radar_extract_builtin_registry radar_extract_eigen_solvers radar_extract_ct_icp
                                       radar_extract_warnings)

# Short run: 40 scans (~100 m) of sim-F2 with K-strongest; must print the KITTI-style errors.
add_test(NAME odometry_sim_short
         COMMAND odometry --dataset sim-F2-short --extractor kstrong --preset paper-F2
                 --out "${CMAKE_CURRENT_BINARY_DIR}/sim_short.tum" --format tum
                 --plot "${CMAKE_CURRENT_BINARY_DIR}/sim_short.svg" --param sim.max_frames=40)
set_tests_properties(odometry_sim_short PROPERTIES LABELS "odometry" TIMEOUT 600
                     PASS_REGULAR_EXPRESSION "frame-to-frame error")

# A bad odometry setting is refused before any scan, naming the option as typed.
add_test(NAME odometry_bad_icp_parameter
         COMMAND odometry --dataset sim-F2-short --extractor kstrong
                 --out "${CMAKE_CURRENT_BINARY_DIR}/bad_icp.tum" --param icp.no_such_key=1)
set_tests_properties(odometry_bad_icp_parameter PROPERTIES LABELS "odometry" TIMEOUT 60
                     PASS_REGULAR_EXPRESSION "--param icp[.]no_such_key: unknown; valid: ")

# The azimuth-smear heading bias (docs/odometry.md, "The Oxford heading bias"): the whole
# sim-F2-short drive (77 scans, one 90 deg left turn) must end within 1 deg of the ground
# truth's heading (+0.20 deg measured), and the same drive with the insertion order reversed,
# which keeps every voxel's point at the late end of its smear, must not (+4.2 deg): the
# simulator smears targets over the beam like the real sensor, so a change of the map's point
# choice that brings the bias back fails here. About 15 s each in Release: labelled "long".
add_test(NAME odometry_sim_heading
         COMMAND odometry --dataset sim-F2-short --extractor kstrong --preset paper-F2
                 --out "${CMAKE_CURRENT_BINARY_DIR}/sim_heading.tum" --format tum --quiet
                 --max-end-heading-error-deg 1.0)
set_tests_properties(odometry_sim_heading PROPERTIES LABELS "odometry;long" TIMEOUT 900)
add_test(NAME odometry_sim_heading_latest_azimuth
         COMMAND odometry --dataset sim-F2-short --extractor kstrong --preset paper-F2
                 --out "${CMAKE_CURRENT_BINARY_DIR}/sim_heading_latest.tum" --format tum --quiet
                 --param icp.map_insert_order=latest_azimuth --max-end-heading-error-deg 1.0)
set_tests_properties(odometry_sim_heading_latest_azimuth PROPERTIES LABELS "odometry;long"
                     TIMEOUT 900 PASS_REGULAR_EXPRESSION "FAILED: end heading error")

# Regression checks on the first testing sequence of each firmware (~1 km; K-strongest, paper
# preset; 15-60 s wall in Release each, so labelled "long" and left out of the sanitizer run).
# Each bound is set from two ensembles of the checked run, not from the run itself (one run
# spreads over +-0.5 points under changes that should change nothing; docs/odometry.md, "How
# the two 1 km bounds are set"): 17 null perturbations of the ICP's numerical path and 16 draws
# of the simulator's noise, clutter field and traffic; bound = the larger mean + 4 sd, rounded
# up to 0.1 %. A correct change then fails with a probability of about 1e-5 (normal model); a
# regression that shifts the run by 1.3-1.5 points (F1) / 1.6-1.7 (F2) fails 95 % of the time,
# by ~1.1 / ~1.3 points half the time (motion compensation off: 9-10 %, l2 loss 4.7-9.5 %).
# Issue 14's 0.8 % on sim-F2 is a target for the four-sequence ensemble mean, not for this run.
add_test(NAME odometry_sim_f2_1km
         COMMAND odometry --dataset sim-F2 --extractor kstrong --preset paper-F2
                 --out "${CMAKE_CURRENT_BINARY_DIR}/sim_f2.tum" --format tum --quiet
                 --plot "${CMAKE_CURRENT_BINARY_DIR}/sim_f2.svg" --max-kitti-percent 2.2)
set_tests_properties(odometry_sim_f2_1km PROPERTIES LABELS "odometry;long" TIMEOUT 1800)
# The F1 city drive (lost, 22.9 %, while simulated traffic could enclose the sensor); its bound
# from the same two ensembles.
add_test(NAME odometry_sim_f1_1km
         COMMAND odometry --dataset sim-F1 --extractor kstrong --preset paper-F1
                 --out "${CMAKE_CURRENT_BINARY_DIR}/sim_f1.tum" --format tum --quiet
                 --max-kitti-percent 2.5)
set_tests_properties(odometry_sim_f1_1km PROPERTIES LABELS "odometry;long" TIMEOUT 1800)
# The same run without motion compensation must be measurably worse: it has to exceed 3 %
# (it reaches about 9 %), i.e. the example's own check must report FAILED.
add_test(NAME odometry_sim_f2_1km_no_compensation
         COMMAND odometry --dataset sim-F2 --extractor kstrong --preset paper-F2
                 --out "${CMAKE_CURRENT_BINARY_DIR}/sim_f2_rigid.tum" --format tum --quiet
                 --param icp.motion_compensation=0 --max-kitti-percent 3.0)
set_tests_properties(odometry_sim_f2_1km_no_compensation PROPERTIES
                     LABELS "odometry;long" TIMEOUT 1800
                     PASS_REGULAR_EXPRESSION "FAILED: [0-9.]+ % > 3.000 %")

# Issue 14's Oxford end heading, as docs/odometry.md ("What ten Oxford steps can resolve")
# proposes it: within 0.3 deg of the nearest independent reference, the ground truth's -1.96 deg
# or a direct dense registration of the first and last scans (-2.61 deg, the lower of its two
# settings; scripts/analysis/oxford_dense_registration.py --pairs 0-10). paper-F1 ends at
# -2.63 deg (0.02 from the dense reference); paper-F2 (-3.05) does not meet it and is not held.
# Registered when the shared data is present, as the extract example's Oxford tests; ~1 s.
set(_oxford "${PROJECT_SOURCE_DIR}/../shared/data/oxford_tiny")
if(EXISTS "${_oxford}/radar")
  add_test(NAME odometry_oxford_f1_heading
           COMMAND odometry --dataset "oxford:${_oxford}" --extractor kstrong --preset paper-F1
                   --out "${CMAKE_CURRENT_BINARY_DIR}/oxford_f1.tum" --format tum --quiet
                   --reference-end-heading-deg -2.61 --max-end-heading-error-deg 0.3)
  set_tests_properties(odometry_oxford_f1_heading PROPERTIES LABELS "odometry" TIMEOUT 300)
  # paper-F2 in range since the end knot centres the first-azimuth stamp (-2.85 deg; -3.05
  # with the knot at the latest point).
  add_test(NAME odometry_oxford_f2_heading
           COMMAND odometry --dataset "oxford:${_oxford}" --extractor kstrong --preset paper-F2
                   --out "${CMAKE_CURRENT_BINARY_DIR}/oxford_f2.tum" --format tum --quiet
                   --reference-end-heading-deg -2.61 --max-end-heading-error-deg 0.3)
  set_tests_properties(odometry_oxford_f2_heading PROPERTIES LABELS "odometry" TIMEOUT 300)
endif()
