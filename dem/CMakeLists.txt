# The DEM engine: particles, interaction table, neighbour search, contact force loop, integrator,
# geometries and triangle meshes, factories, staged protocols, checkpoints, VTK output and the
# generic runner. It knows no scenario kind: heap, uniaxial and spreading plug in from
# scenarios/ through ScenarioDriver and history stop conditions (scenario_driver.hpp).
file(GLOB TABOR_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tabor_dem STATIC ${TABOR_DEM_SOURCES})
add_library(tabor::dem ALIAS tabor_dem)
set_target_properties(tabor_dem PROPERTIES EXPORT_NAME dem POSITION_INDEPENDENT_CODE ON)
target_include_directories(tabor_dem PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(tabor_dem PRIVATE ${TABOR_WARNINGS})
target_link_libraries(tabor_dem PUBLIC tabor::laws tabor::core nlohmann_json::nlohmann_json fmt::fmt)
if(TABOR_WITH_OPENMP)
  target_link_libraries(tabor_dem PUBLIC OpenMP::OpenMP_CXX)
endif()
install(TARGETS tabor_dem EXPORT TaborTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
