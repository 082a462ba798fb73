# Tabor laws: the contact laws as pure functions of plain numbers (Hertz, JKR variants, DMT,
# Thornton–Ning, EEPA, rolling stiffness), the `tabulated` law built from FEM force–approach
# curves (reader, writer, monotone interpolation, branch switching) and the one map between DEM
# contact parameters and the FEM's non-dimensional (Maugis) scales. Used by the engine, the FEM
# reference, verification and the CLI alike; depends on no other Tabor library.
add_library(tabor_laws STATIC src/contact_laws.cpp src/parameter_map.cpp src/tabulated_law.cpp)
add_library(tabor::laws ALIAS tabor_laws)
set_target_properties(tabor_laws PROPERTIES EXPORT_NAME laws POSITION_INDEPENDENT_CODE ON)
target_include_directories(tabor_laws PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(tabor_laws PRIVATE ${TABOR_WARNINGS})
target_link_libraries(tabor_laws PUBLIC fmt::fmt)
install(TARGETS tabor_laws EXPORT TaborTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
