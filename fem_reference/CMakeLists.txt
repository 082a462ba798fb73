# FEM reference (deal.II): axisymmetric adhesive contact of an elastic half-space and a rigid
# sphere profile (the two-sphere contact in R*, E*). Only src/solver.cpp includes deal.II (dim = 2
# only), so the deal.II compile cost is one translation unit; src/patch3d.cpp is the 3-D elastic
# block under a rigid patch (p4est mesh, Trilinos CG + ML AMG), its own translation unit, and
# src/patch3d_compliance.cpp (the same block condensed onto the patch nodes, for partial slip) a
# third; src/partial_slip.cpp (the active-set history on that condensed model) has no deal.II.
if(NOT TARGET ${DEAL_II_TARGET_RELEASE})
  include(${DEAL_II_TARGET_CONFIG})  # the imported deal.ii targets (what deal_ii_setup_target would do)
endif()
add_library(tabor_fem STATIC src/physics.cpp src/input.cpp src/solver.cpp src/patch3d_input.cpp src/patch3d.cpp
            src/patch3d_compliance.cpp src/partial_slip.cpp)
add_library(tabor::fem ALIAS tabor_fem)
set_target_properties(tabor_fem PROPERTIES EXPORT_NAME fem)
target_include_directories(tabor_fem PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(tabor_fem PRIVATE ${TABOR_WARNINGS})
target_link_libraries(tabor_fem PUBLIC tabor::laws tabor::core nlohmann_json::nlohmann_json)  # not the engine it checks
# deal.II's own headers (and the MPI/Trilinos/PETSc ones they pull in) as system headers: our
# warnings stay on for our code only. deal.II's imported target carries the link line.
target_include_directories(tabor_fem SYSTEM PRIVATE ${DEAL_II_INCLUDE_DIRS})
target_compile_definitions(tabor_fem PRIVATE ${DEAL_II_USER_DEFINITIONS})
target_link_libraries(tabor_fem PRIVATE ${DEAL_II_TARGET_RELEASE})
target_compile_definitions(tabor_fem PUBLIC TABOR_HAVE_FEM=1)
install(TARGETS tabor_fem EXPORT TaborTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# the mesh and block-size study of the 3-D patch stiffness (docs/fem_reference.md)
add_executable(tabor_patch3d_study tools/patch3d_study.cpp)
target_compile_options(tabor_patch3d_study PRIVATE ${TABOR_WARNINGS})
target_link_libraries(tabor_patch3d_study PRIVATE tabor_fem)
# the mesh study of partial slip (docs/fem_reference.md, "Partial slip")
add_executable(tabor_partial_slip_study tools/partial_slip_study.cpp)
target_compile_options(tabor_partial_slip_study PRIVATE ${TABOR_WARNINGS})
target_link_libraries(tabor_partial_slip_study PRIVATE tabor_fem)
