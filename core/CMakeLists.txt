# Tabor core: the vocabulary every other library shares — input reading (TOML files, `--set`
# overrides, ConfigError naming file, line and key), Vec3, the binary format of checkpoints,
# atomic result files and stderr logging. Depends on no other Tabor library.
add_library(tabor_core STATIC src/config.cpp src/binary_io.cpp src/files.cpp)
add_library(tabor::core ALIAS tabor_core)
set_target_properties(tabor_core PROPERTIES EXPORT_NAME core POSITION_INDEPENDENT_CODE ON)
target_include_directories(tabor_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(tabor_core PRIVATE ${TABOR_WARNINGS})
target_compile_definitions(tabor_core PUBLIC TABOR_VERSION="${PROJECT_VERSION}")
target_link_libraries(tabor_core PUBLIC tomlplusplus::tomlplusplus fmt::fmt)
install(TARGETS tabor_core EXPORT TaborTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
