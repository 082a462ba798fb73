# Tabor — trustworthy DEM for cohesive powders.
cmake_minimum_required(VERSION 3.22)
project(Tabor VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TABOR_WITH_OPENMP "Multithread the DEM force loop with OpenMP" ON)
# The FEM reference is built whenever deal.II (>= 9.4, Debian: libdeal.ii-dev) is found.
find_package(deal.II 9.4 QUIET HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR} /usr/share/cmake/deal.II)
option(TABOR_WITH_FEM "Build the deal.II FEM reference (fem_reference/, `tabor fem`, FEM verification cases)" ${deal.II_FOUND})
option(TABOR_WITH_SUNDIALS "Build the SUNDIALS CVODE single-contact references (verification/)" ON)
option(TABOR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TABOR_BUILD_BENCH "Build the benchmarks (bench/)" ON)

option(TABOR_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer (float-cast-overflow included)" OFF)
option(TABOR_BUILD_FUZZERS "Build the libFuzzer targets (fuzz/; clang only; implies TABOR_SANITIZE)" OFF)

include(GNUInstallDirs)

# --- sanitizers (docs/robustness.md): every library and program of this build. Any report aborts
# (no recovery), so a test or a fuzzer sees it as a crash. ---------------------------------------
if(TABOR_SANITIZE OR TABOR_BUILD_FUZZERS)
  set(TABOR_SANITIZER_FLAGS -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${TABOR_SANITIZER_FLAGS})
  add_link_options(${TABOR_SANITIZER_FLAGS})
endif()
if(TABOR_BUILD_FUZZERS)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# --- dependencies: one find_package each, with the Debian package that provides it ------------
macro(tabor_require pkg debian)
  find_package(${pkg} ${ARGN} QUIET)
  if(NOT ${pkg}_FOUND)
    message(FATAL_ERROR "Tabor needs ${pkg}. On Debian 12: apt-get install ${debian} "
                        "(or run scripts/install_deps.sh, which `make test` calls).")
  endif()
endmacro()

tabor_require(tomlplusplus libtomlplusplus-dev)
tabor_require(nlohmann_json nlohmann-json3-dev)
tabor_require(fmt libfmt-dev)
tabor_require(CLI11 libcli11-dev)
tabor_require(OpenTURNS libopenturns-dev)
tabor_require(MPI "libopenmpi-dev openmpi-bin" COMPONENTS CXX)
if(TABOR_WITH_OPENMP)
  tabor_require(OpenMP "g++ (libgomp)")
endif()
if(TABOR_WITH_SUNDIALS)
  tabor_require(SUNDIALS libsundials-dev)
endif()
if(TABOR_WITH_FEM AND NOT deal.II_FOUND)
  message(FATAL_ERROR "TABOR_WITH_FEM is ON but deal.II (>= 9.4) was not found. On Debian 12: "
                      "apt-get install libdeal.ii-dev (or run scripts/install_deps.sh), or configure with "
                      "-DTABOR_WITH_FEM=OFF.")
endif()

set(TABOR_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  # -O3 without -ffast-math: bitwise reproducibility and IEEE semantics matter more than 5 %.
  # -fno-math-errno only drops the errno branch around each square root (sqrtsd is exact, the
  # results are bitwise the same; nothing in Tabor reads errno).
  add_compile_options(-O3 -fno-math-errno)
endif()

# One Tabor library: target tabor_NAME (alias tabor::NAME, exported as NAME) from SOURCES, its
# include/ folder public, the project's warnings, installed with its headers.
function(tabor_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  add_library(tabor_${name} STATIC ${ARG_SOURCES})
  add_library(tabor::${name} ALIAS tabor_${name})
  set_target_properties(tabor_${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  target_include_directories(tabor_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_options(tabor_${name} PRIVATE ${TABOR_WARNINGS})
  install(TARGETS tabor_${name} EXPORT TaborTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# Libraries, bottom up (docs/architecture.md): core and laws use no other Tabor library; the
# engine uses both; scenarios use the engine; the FEM reference uses core and laws only.
add_subdirectory(core)
add_subdirectory(laws)
add_subdirectory(dem)
add_subdirectory(scenarios)
add_subdirectory(calibration)
if(TABOR_WITH_FEM)
  add_subdirectory(fem_reference)
endif()
add_subdirectory(verification)
add_subdirectory(cli)

if(TABOR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TABOR_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(TABOR_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# --- the report renderers: `tabor` finds them at run time in share/tabor/reports beside its own
# folder (cli/report_scripts.hpp), in the build tree as in an installed tree ----------------------
file(GLOB TABOR_REPORT_SCRIPTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/reports/*.py)
add_custom_target(tabor_reports ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/share/tabor/reports
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${TABOR_REPORT_SCRIPTS} ${PROJECT_BINARY_DIR}/share/tabor/reports
  COMMENT "Copying the report renderers to share/tabor/reports")
add_dependencies(tabor tabor_reports)
install(FILES ${TABOR_REPORT_SCRIPTS} DESTINATION ${CMAKE_INSTALL_DATADIR}/tabor/reports)

# --- exported targets: find_package(Tabor) gives tabor::core, laws, dem, scenarios, ... --------
include(CMakePackageConfigHelpers)
install(EXPORT TaborTargets NAMESPACE tabor:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Tabor)
configure_package_config_file(cmake/TaborConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/TaborConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Tabor)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/TaborConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/TaborConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/TaborConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Tabor)
export(EXPORT TaborTargets NAMESPACE tabor:: FILE ${CMAKE_CURRENT_BINARY_DIR}/TaborTargets.cmake)
