# Tabor scenarios: the heap, uniaxial and spreading drivers with their readouts, the stop
# conditions judged on a stage's history (the uniaxial plateau), and the run API: run a scenario
# file and get its summary and readouts in memory, or an ensemble over seeds (run.hpp).
file(GLOB TABOR_SCENARIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
tabor_library(scenarios SOURCES ${TABOR_SCENARIO_SOURCES})
target_link_libraries(tabor_scenarios PUBLIC tabor::dem)
