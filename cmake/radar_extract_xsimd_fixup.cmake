# Debian 12's libxsimd-dev 8.1 exports a target whose INTERFACE_LINK_LIBRARIES names "xtl",
# but neither ships nor looks for xtl; linking it then fails with "cannot find -lxtl".
# xsimd needs xtl only for optional xtl::xcomplex support, so an empty stand-in is enough.
if(TARGET xsimd AND NOT TARGET xtl)
  get_target_property(_radar_extract_xsimd_links xsimd INTERFACE_LINK_LIBRARIES)
  if(_radar_extract_xsimd_links MATCHES "(^|;)xtl(;|$)")
    find_package(xtl QUIET)
    if(NOT TARGET xtl)
      add_library(xtl INTERFACE IMPORTED)
    endif()
  endif()
  unset(_radar_extract_xsimd_links)
endif()
