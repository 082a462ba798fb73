# The DEM library: contact laws, particles, neighbour search, integrator, geometries, factories,
# staged protocols, I/O. Every .cpp in src/ (and scenarios/) is part of it.
file(GLOB TABOR_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
                                             ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/*.cpp)
add_library(tabor_dem STATIC ${TABOR_DEM_SOURCES})
add_library(tabor::dem ALIAS tabor_dem)
set_target_properties(tabor_dem PROPERTIES EXPORT_NAME dem POSITION_INDEPENDENT_CODE ON)
target_include_directories(tabor_dem PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(tabor_dem PRIVATE ${TABOR_WARNINGS})
target_compile_definitions(tabor_dem PUBLIC TABOR_VERSION="${PROJECT_VERSION}")
target_link_libraries(tabor_dem PUBLIC tabor::coupling tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json fmt::fmt)
if(TABOR_WITH_OPENMP)
  target_link_libraries(tabor_dem PUBLIC OpenMP::OpenMP_CXX)
endif()
install(TARGETS tabor_dem EXPORT TaborTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The scenario drivers render their figures with reports/scenario_figures.py (found here first).
target_compile_definitions(tabor_dem PRIVATE TABOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
