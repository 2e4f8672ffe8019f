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

# Eigen's fixed-size decompositions (2x2 and 12x12 SelfAdjointEigenSolver, 6x6 LLT) cost about
# 8 s of g++ each to instantiate in every unit that includes odometry/ct_icp.hpp,
# odometry/voxel_submap.hpp or extractors/cfear.hpp, used or not. The project's heavy targets
# compile them once (cmake/compiled/eigen_solvers.cpp) and see explicit instantiation
# declarations through a forced include; users' builds are unaffected (docs/design.md, "CI").
add_library(radar_extract_eigen_solvers STATIC ${PROJECT_SOURCE_DIR}/cmake/compiled/eigen_solvers.cpp)
# Linked into the Python module too.
set_target_properties(radar_extract_eigen_solvers PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(radar_extract_eigen_solvers PUBLIC
  "SHELL:-include ${PROJECT_SOURCE_DIR}/cmake/compiled/eigen_solvers.hpp")
target_link_libraries(radar_extract_eigen_solvers PUBLIC radar_extract PRIVATE radar_extract_warnings)
target_link_libraries(radar_extract_builtin_registry PRIVATE radar_extract_eigen_solvers)

# ct_icp's registration bodies (odometry/ct_icp/registration.hpp: the Ceres problem, its cost
# functions, the coarse search, the map update) cost about 20 s of g++ in every unit that
# includes odometry/ct_icp.hpp or odometry/pipeline.hpp. The project's odometry targets compile
# them once (cmake/compiled/ct_icp.cpp) and see only the class's declarations; users' builds
# are unaffected (docs/design.md, "CI"). benchmarks/odometry does not link it, so the
# header-only path is still compiled (with -Werror) in the project's g++ build.
if(TARGET radar_extract::odometry)
  add_library(radar_extract_ct_icp STATIC ${PROJECT_SOURCE_DIR}/cmake/compiled/ct_icp.cpp)
  # Linked into the Python module too.
  set_target_properties(radar_extract_ct_icp PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_definitions(radar_extract_ct_icp PUBLIC RADAR_EXTRACT_SEPARATE_CT_ICP)
  target_link_libraries(radar_extract_ct_icp PUBLIC radar_extract::odometry
                                             PRIVATE radar_extract_eigen_solvers radar_extract_warnings)
endif()
