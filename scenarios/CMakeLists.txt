# Tabor scenarios: the heap, uniaxial and spreading drivers with their readouts, the stop
# conditions judged on a stage's history (the uniaxial plateau), and the run API: run a scenario
# file and get its summary and readouts in memory, or an ensemble over seeds (run.hpp).
file(GLOB TABOR_SCENARIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tabor_scenarios STATIC ${TABOR_SCENARIO_SOURCES})
add_library(tabor::scenarios ALIAS tabor_scenarios)
set_target_properties(tabor_scenarios PROPERTIES EXPORT_NAME scenarios POSITION_INDEPENDENT_CODE ON)
target_include_directories(tabor_scenarios PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(tabor_scenarios PRIVATE ${TABOR_WARNINGS})
target_link_libraries(tabor_scenarios PUBLIC tabor::dem)
install(TARGETS tabor_scenarios EXPORT TaborTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
