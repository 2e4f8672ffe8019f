# The project's own targets compile the 13 built-in registry entries once
# (extractors/builtin_registry.hpp), not in each of the ~10 translation units that include
# extractors/registry.hpp: every such unit instantiates all 13 extractors otherwise (about
# 25 s of g++ each). Users can do the same (docs/extractors.md, "Compile time"); the library
# itself stays header-only, and examples/custom_extractor and the Python module use it so.
add_library(radar_extract_builtin_registry STATIC
            ${PROJECT_SOURCE_DIR}/cmake/compiled/builtin_registry.cpp)
target_compile_definitions(radar_extract_builtin_registry PUBLIC
                           RADAR_EXTRACT_SEPARATE_BUILTIN_REGISTRY)
target_link_libraries(radar_extract_builtin_registry PUBLIC radar_extract
                                                     PRIVATE radar_extract_warnings)
