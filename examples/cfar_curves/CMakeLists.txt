# Pfa-vs-T (closed forms) and Pd-vs-SNR (closed form for CA, Monte Carlo for all) as SVG.
add_executable(cfar_curves cfar_curves.cpp)
target_link_libraries(cfar_curves PRIVATE radar_extract::radar_extract CLI11::CLI11 fmt::fmt
                                          radar_extract_warnings)
add_test(NAME cfar_curves COMMAND cfar_curves --out "${CMAKE_CURRENT_BINARY_DIR}/curves"
                                              --trials 5000)
set_tests_properties(cfar_curves PROPERTIES LABELS "cfar" PASS_REGULAR_EXPRESSION "wrote .*pd_vs_snr.svg")
