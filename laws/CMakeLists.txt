# Tabor laws: the contact laws as pure functions of plain numbers (Hertz, JKR variants, DMT,
# Thornton–Ning, EEPA, rolling stiffness), the `tabulated` law built from FEM force–approach
# curves (reader, writer, monotone interpolation, branch switching) and the one map between DEM
# contact parameters and the FEM's non-dimensional (Maugis) scales. Used by the engine, the FEM
# reference, verification and the CLI alike; depends on no other Tabor library.
tabor_library(laws SOURCES src/contact_laws.cpp src/parameter_map.cpp src/tabulated_law.cpp)
target_link_libraries(tabor_laws PUBLIC fmt::fmt)
