# The DEM engine: particles, interaction table, neighbour search, contact force loop, integrator,
# geometries and triangle meshes, factories, staged protocols, checkpoints, VTK output and the
# generic runner. It knows no scenario kind: heap, uniaxial and spreading plug in from
# scenarios/ through ScenarioDriver and history stop conditions (scenario_driver.hpp).
file(GLOB TABOR_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
tabor_library(dem SOURCES ${TABOR_DEM_SOURCES})
target_link_libraries(tabor_dem PUBLIC tabor::laws tabor::core nlohmann_json::nlohmann_json fmt::fmt)
if(TABOR_WITH_OPENMP)
  target_link_libraries(tabor_dem PUBLIC OpenMP::OpenMP_CXX)
endif()
