# Tabor core: the vocabulary every other library shares — input reading (TOML files, `--set`
# overrides, ConfigError naming file, line and key), Vec3, the binary format of checkpoints,
# atomic result files and stderr logging. Depends on no other Tabor library.
tabor_library(core SOURCES src/config.cpp src/binary_io.cpp src/files.cpp)
target_compile_definitions(tabor_core PUBLIC TABOR_VERSION="${PROJECT_VERSION}")
target_link_libraries(tabor_core PUBLIC tomlplusplus::tomlplusplus fmt::fmt)
