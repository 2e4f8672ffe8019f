# Consumer tests: a separate project builds against radar_extract in each of the four ways a
# user can depend on it. ctest --build-and-test configures and builds it from scratch.
set(_consumer_src ${CMAKE_CURRENT_SOURCE_DIR}/consumer)
set(_consumer_bin ${CMAKE_CURRENT_BINARY_DIR})
set(_generator_args --build-generator "${CMAKE_GENERATOR}")

function(radar_extract_consumer_test mode)
  add_test(NAME "package: ${mode}"
    COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${_consumer_src} ${_consumer_bin}/${mode}
      ${_generator_args} --build-noclean
      --build-options -DCONSUMER_MODE=${mode} -DCMAKE_BUILD_TYPE=Release
        -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} ${ARGN}
      --test-command ${CMAKE_CTEST_COMMAND} --output-on-failure)
  set_tests_properties("package: ${mode}" PROPERTIES LABELS package)
endfunction()

radar_extract_consumer_test(build_tree -Dradar_extract_DIR=${PROJECT_BINARY_DIR})
radar_extract_consumer_test(add_subdirectory -DRADAR_EXTRACT_SOURCE_DIR=${PROJECT_SOURCE_DIR})
radar_extract_consumer_test(fetchcontent -DRADAR_EXTRACT_SOURCE_DIR=${PROJECT_SOURCE_DIR})

# The installed mode installs this build tree into a private prefix first (a ctest fixture).
set(_prefix ${CMAKE_CURRENT_BINARY_DIR}/installed_prefix)
add_test(NAME "package: install"
  COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${_prefix})
set_tests_properties("package: install" PROPERTIES FIXTURES_SETUP radar_extract_installed
                                                   LABELS package)
radar_extract_consumer_test(installed -DCMAKE_PREFIX_PATH=${_prefix})
set_tests_properties("package: installed" PROPERTIES FIXTURES_REQUIRED radar_extract_installed)
