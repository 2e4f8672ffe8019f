# Warnings as errors for the project's own targets only (tests, examples, benchmarks).
# Never linked into an exported target, so consumers keep their own flags.
add_library(radar_extract_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(radar_extract_warnings INTERFACE
    -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow
    -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
    -Wnull-dereference -Wdouble-promotion -Wimplicit-fallthrough)
  # g++ 12 at -O2/-O3 reports false -Wrestrict (and -Wstringop-overflow) warnings inside
  # libstdc++'s std::string concatenation (GCC bugs 105329, 105651); they are not ours.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(radar_extract_warnings INTERFACE -Wno-restrict -Wno-stringop-overflow)
  endif()
  if(RADAR_EXTRACT_WERROR)
    target_compile_options(radar_extract_warnings INTERFACE -Werror)
  endif()
endif()
