# The code fingerprint generator (cmake/radar_extract_write_fingerprint.cmake) on files of its
# own: the fingerprint follows content (not time), path and the build line; the generated unit
# is rewritten only when the fingerprint changes; a missing input is an error naming it.
# Usage: cmake -DWRITER=<writer script> -DWORK=<scratch folder> -P check_code_fingerprint.cmake
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}/src")
set(_out "${WORK}/fingerprint.cpp")

# fingerprint(<var> <build line> <file>...): runs the writer, returns the 16 digits.
function(fingerprint var build)
  set(_list "build: ${build}\n")
  foreach(_f ${ARGN})
    string(APPEND _list "${WORK}/src/${_f}\n")
  endforeach()
  file(WRITE "${WORK}/inputs.txt" "${_list}")
  execute_process(COMMAND ${CMAKE_COMMAND} -DINPUTS=${WORK}/inputs.txt -DROOT=${WORK}
                          -DOUT=${_out} -DFUNCTION=check::code_fingerprint -P ${WRITER}
                  RESULT_VARIABLE _rc ERROR_VARIABLE _err)
  if(NOT _rc EQUAL 0)
    set(${var} "error: ${_err}" PARENT_SCOPE)
    return()
  endif()
  file(READ "${_out}" _code)
  if(NOT _code MATCHES "return \"([0-9a-f]+)\";")
    message(FATAL_ERROR "FAIL: no fingerprint in ${_out}:\n${_code}")
  endif()
  string(LENGTH "${CMAKE_MATCH_1}" _n)
  if(NOT _n EQUAL 16)
    message(FATAL_ERROR "FAIL: '${CMAKE_MATCH_1}' is not 16 hex digits")
  endif()
  set(${var} "${CMAKE_MATCH_1}" PARENT_SCOPE)
endfunction()
function(expect what a op b)
  if((op STREQUAL "==" AND NOT a STREQUAL b) OR (op STREQUAL "!=" AND a STREQUAL b))
    message(FATAL_ERROR "FAIL: ${what}: '${a}' ${op} '${b}' does not hold")
  endif()
endfunction()

file(WRITE "${WORK}/src/a.hpp" "int a();\n")
file(WRITE "${WORK}/src/b.hpp" "int b();\n")
fingerprint(base "g++ 12 | Release | -O3" a.hpp b.hpp)
file(READ "${_out}" _first)
fingerprint(again "g++ 12 | Release | -O3" a.hpp b.hpp)
expect("same inputs" "${again}" == "${base}")

file(TIMESTAMP "${_out}" _before "%s")
execute_process(COMMAND ${CMAKE_COMMAND} -E sleep 1.2)
fingerprint(again "g++ 12 | Release | -O3" a.hpp b.hpp)
file(TIMESTAMP "${_out}" _after "%s")
expect("an unchanged fingerprint leaves the generated unit alone" "${_after}" == "${_before}")

file(WRITE "${WORK}/src/a.hpp" "int a();  // edited\n")
fingerprint(edited "g++ 12 | Release | -O3" a.hpp b.hpp)
expect("edited a.hpp" "${edited}" != "${base}")
file(READ "${_out}" _now)
expect("the generated unit follows an edit" "${_now}" != "${_first}")

file(WRITE "${WORK}/src/a.hpp" "int a();\n")  # same content again, newer time: same fingerprint
fingerprint(restored "g++ 12 | Release | -O3" a.hpp b.hpp)
expect("content restored" "${restored}" == "${base}")

fingerprint(flags "g++ 12 | Release | -O2" a.hpp b.hpp)
expect("other flags" "${flags}" != "${base}")

file(RENAME "${WORK}/src/b.hpp" "${WORK}/src/c.hpp")
fingerprint(renamed "g++ 12 | Release | -O3" a.hpp c.hpp)
expect("a renamed file" "${renamed}" != "${base}")

fingerprint(missing "g++ 12 | Release | -O3" a.hpp b.hpp)
if(NOT missing MATCHES "^error: " OR NOT missing MATCHES "src/b\\.hpp" OR NOT missing MATCHES "does not exist")
  message(FATAL_ERROR "FAIL: a missing input gave '${missing}'")
endif()
message("PASS: fingerprint ${base}; follows content, path and build line; unchanged -> not rewritten")
