# radar_extract_code_fingerprint(<target> <namespace::function> [<extra glob>...]):
# compiles into <target> a generated function returning a fingerprint of what decides its
# results: the library's headers, the compiled units in cmake/compiled, examples/common, the
# calling folder's sources and the extra globs (by content, not time), plus the compiler, its
# version, the build type and flags, and the Eigen and Ceres versions. The study keys its stored
# units on it (docs/study.md), so a code change without a version bump is not served stale
# results. A header edit regenerates one small .cpp and relinks <target>; nothing else rebuilds.
set(_radar_extract_fingerprint_script ${CMAKE_CURRENT_LIST_DIR}/radar_extract_write_fingerprint.cmake)
function(radar_extract_code_fingerprint target function)
  file(GLOB_RECURSE _files CONFIGURE_DEPENDS
       ${PROJECT_SOURCE_DIR}/include/radar_extract/*.hpp
       ${PROJECT_SOURCE_DIR}/cmake/compiled/*.hpp ${PROJECT_SOURCE_DIR}/cmake/compiled/*.cpp
       ${PROJECT_SOURCE_DIR}/examples/common/*.hpp
       ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${ARGN})
  list(SORT _files)
  string(TOUPPER "${CMAKE_BUILD_TYPE}" _config)
  set(_build "build: ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} | ${CMAKE_BUILD_TYPE}"
             " | ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_config}} | Eigen ${Eigen3_VERSION}"
             " | Ceres ${Ceres_VERSION}")
  string(JOIN "" _build ${_build})
  string(JOIN "\n" _paths ${_files})
  set(_inputs ${CMAKE_CURRENT_BINARY_DIR}/${target}_fingerprint_inputs.txt)
  set(_old "")
  if(EXISTS ${_inputs})
    file(READ ${_inputs} _old)
  endif()
  if(NOT _old STREQUAL "${_build}\n${_paths}\n")  # unchanged: no rebuild after a re-configure
    file(WRITE ${_inputs} "${_build}\n${_paths}\n")
  endif()
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/${target}_code_fingerprint.cpp)
  add_custom_command(OUTPUT ${_out}
    COMMAND ${CMAKE_COMMAND} -DINPUTS=${_inputs} -DROOT=${PROJECT_SOURCE_DIR} -DOUT=${_out}
            -DFUNCTION=${function} -P ${_radar_extract_fingerprint_script}
    DEPENDS ${_files} ${_inputs} ${_radar_extract_fingerprint_script}
    COMMENT "Code fingerprint of ${target}" VERBATIM)
  target_sources(${target} PRIVATE ${_out})
endfunction()
