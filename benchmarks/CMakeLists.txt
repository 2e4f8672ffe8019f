# Google Benchmark; each benchmark measures a reference side by side in the same run.
find_package(benchmark REQUIRED)
find_package(fmt REQUIRED)

# Every sub-folder with a CMakeLists.txt is one program (or a small group of them).
file(GLOB _children LIST_DIRECTORIES true CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*")
list(SORT _children)
foreach(_child IN LISTS _children)
  if(IS_DIRECTORY "${_child}" AND EXISTS "${_child}/CMakeLists.txt")
    add_subdirectory("${_child}")
  endif()
endforeach()
