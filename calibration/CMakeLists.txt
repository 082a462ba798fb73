# Tabor calibration: campaign files, space-filling designs, runs through the scenarios' run API
# with a cache and local processes, Gaussian-process emulators (OpenTURNS), history matching and
# calibration.json; runs on local processes or MPI ranks. Needs OpenTURNS (Debian 12:
# libopenturns-dev) and MPI (libopenmpi-dev).
file(GLOB TABOR_CALIBRATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
tabor_library(calibration SOURCES ${TABOR_CALIBRATION_SOURCES})
target_link_libraries(tabor_calibration PUBLIC tabor::scenarios nlohmann_json::nlohmann_json PRIVATE OT MPI::MPI_CXX)
