if(NOT TARGET radar_extract::io OR NOT TARGET radar_extract::odometry)
  message(STATUS "compare_extractors: needs radar_extract::io and radar_extract::odometry, skipped")
  return()
endif()
add_executable(compare_extractors compare_extractors.cpp)
target_link_libraries(compare_extractors PRIVATE radar_extract::io radar_extract::odometry
                                                 CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json
                                                 radar_extract_builtin_registry radar_extract_eigen_solvers radar_extract_ct_icp
                                                 radar_extract_warnings)
# The stored units' key includes this build's code fingerprint (docs/study.md, "Resumable").
radar_extract_code_fingerprint(compare_extractors study::code_fingerprint)
find_package(Threads REQUIRED)
target_link_libraries(compare_extractors PRIVATE Threads::Threads)
# The shipped tuning ranges (overridable with --ranges).
target_compile_definitions(compare_extractors PRIVATE
  RADAR_EXTRACT_TUNING_RANGES="${CMAKE_CURRENT_SOURCE_DIR}/tuning_ranges.json")

# The whole chain on the short simulated F2 dataset (about 150 m): K-strongest through the
# odometry, the KITTI numbers printed and the report written.
add_test(NAME compare_extractors_sim_short
         COMMAND compare_extractors --dataset sim-F2-short --extractors kstrong --quiet
                 --out "${CMAKE_CURRENT_BINARY_DIR}/sim_short")
set_tests_properties(compare_extractors_sim_short PROPERTIES LABELS "eval" TIMEOUT 900
                     PASS_REGULAR_EXPRESSION "kstrong \\| paper-F2 \\| [*]*[0-9.]+/[0-9.]+[*]* .*wrote .*report.md")
# All 13 extractors by name, extraction only, on a few scans: runtime and point statistics.
add_test(NAME compare_extractors_all_extraction_only
         COMMAND compare_extractors --dataset sim-F1-short --max-frames 4 --no-odometry --quiet
                 --out "${CMAKE_CURRENT_BINARY_DIR}/all_extraction")
set_tests_properties(compare_extractors_all_extraction_only PROPERTIES LABELS "eval" TIMEOUT 900
                     PASS_REGULAR_EXPRESSION "cfear \\| paper-F1 .*wrote .*report.md")

# The study engine and its report (scripts in tests/study): the same figures on 1 and 2
# threads and after resuming; the tuning picks the grid minimum; report.html in headless
# Chromium loads every picture. Labelled long (skipped under ASan, where the Debug odometry is
# ~10x slower): each runs the whole chain several times; the engine's parts are unit-tested
# under ASan in tests/eval/study_engine.cpp.
foreach(_check determinism tuning report_html)
  add_test(NAME compare_extractors_${_check}
           COMMAND bash "${PROJECT_SOURCE_DIR}/tests/study/check_${_check}.sh"
                   $<TARGET_FILE:compare_extractors> "${CMAKE_CURRENT_BINARY_DIR}/check_${_check}")
  set_tests_properties(compare_extractors_${_check} PROPERTIES LABELS "eval;long" TIMEOUT 300
                       PASS_REGULAR_EXPRESSION "PASS:|SKIPPED:")
endforeach()

# Stored units of other code are recomputed (tests/study/check_stale_units.sh: another code
# fingerprint and a 0.1.x file), and the fingerprint follows content, path and build line
# (tests/study/check_code_fingerprint.cmake runs the generator on files of its own).
add_test(NAME compare_extractors_stale_units
         COMMAND bash "${PROJECT_SOURCE_DIR}/tests/study/check_stale_units.sh"
                 $<TARGET_FILE:compare_extractors> "${CMAKE_CURRENT_BINARY_DIR}/check_stale_units")
set_tests_properties(compare_extractors_stale_units PROPERTIES LABELS "eval" TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "PASS:")
# --param icp.KEY=VALUE reaches the odometry and the unit key (tests/study/
# check_odometry_settings.sh: one unit of 3 scans, defaults vs a changed setting, resumed).
add_test(NAME compare_extractors_odometry_settings
         COMMAND bash "${PROJECT_SOURCE_DIR}/tests/study/check_odometry_settings.sh"
                 $<TARGET_FILE:compare_extractors> "${CMAKE_CURRENT_BINARY_DIR}/check_odometry_settings")
set_tests_properties(compare_extractors_odometry_settings PROPERTIES LABELS "eval" TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "PASS:")
add_test(NAME compare_extractors_code_fingerprint
         COMMAND ${CMAKE_COMMAND} -DWRITER=${PROJECT_SOURCE_DIR}/cmake/radar_extract_write_fingerprint.cmake
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/check_code_fingerprint
                 -P "${PROJECT_SOURCE_DIR}/tests/study/check_code_fingerprint.cmake")
set_tests_properties(compare_extractors_code_fingerprint PROPERTIES LABELS "eval"
                     PASS_REGULAR_EXPRESSION "PASS:")

# The Boreas path end to end: `simulate` writes the short F2 testing sequence, the study reads
# it through boreas:DIR and must give the built-in dataset's figures (the z-down Boreas truth
# goes through io::sensor_plane_pose).
add_test(NAME compare_extractors_boreas_path
         COMMAND bash "${PROJECT_SOURCE_DIR}/tests/study/check_boreas_path.sh"
                 $<TARGET_FILE:compare_extractors> $<TARGET_FILE:simulate>
                 "${CMAKE_CURRENT_BINARY_DIR}/check_boreas_path")
set_tests_properties(compare_extractors_boreas_path PROPERTIES LABELS "eval;long" TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "PASS:")

# The Slurm path without a cluster (tests/slurm/check_slurm_steps.sh): --slurm writes the unit
# list and the sbatch array script, which the test runs itself once per array index; a killed
# task and an unreadable result are reported by --status and redone alone; --merge gives the
# local run's report; tuning in three prepared stages gives the local tuning's choice.
add_test(NAME compare_extractors_slurm_steps
         COMMAND bash "${PROJECT_SOURCE_DIR}/tests/slurm/check_slurm_steps.sh"
                 $<TARGET_FILE:compare_extractors> "${CMAKE_CURRENT_BINARY_DIR}/check_slurm_steps")
set_tests_properties(compare_extractors_slurm_steps PROPERTIES LABELS "eval" TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "PASS:")

# A real single-node Slurm cluster (tests/slurm/check_slurm_cluster.sh): munged, slurmctld and
# slurmd on 127.0.0.1 started and stopped by the script; the study as an array job, one task
# killed and resubmitted; --merge equals a local run. `ctest -L slurm` runs it alone; exit 77
# (skipped) only when slurm-wlm/munge are missing and the script is not root.
add_test(NAME slurm
         COMMAND bash "${PROJECT_SOURCE_DIR}/tests/slurm/check_slurm_cluster.sh"
                 $<TARGET_FILE:compare_extractors>)
set_tests_properties(slurm PROPERTIES LABELS "slurm" TIMEOUT 300 SKIP_RETURN_CODE 77)
