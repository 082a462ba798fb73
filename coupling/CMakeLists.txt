# The FEM–DEM bridge (DESIGN.md §2): the `tabulated` normal law built from FEM force–approach
# curves (reader, writer, monotone interpolation, branch switching) and the map between DEM
# contact parameters and the FEM's non-dimensional scales. Plain C++ (no deal.II): the DEM links it.
add_library(tabor_coupling STATIC src/parameter_map.cpp src/tabulated_law.cpp)
add_library(tabor::coupling ALIAS tabor_coupling)
set_target_properties(tabor_coupling PROPERTIES EXPORT_NAME coupling POSITION_INDEPENDENT_CODE ON)
target_include_directories(tabor_coupling PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(tabor_coupling PRIVATE ${TABOR_WARNINGS})
target_link_libraries(tabor_coupling PUBLIC fmt::fmt)
install(TARGETS tabor_coupling EXPORT TaborTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
