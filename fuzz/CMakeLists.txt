# libFuzzer targets (clang only: configure with CMAKE_CXX_COMPILER=clang++ and
# TABOR_BUILD_FUZZERS=ON, which also builds every library with -fsanitize=fuzzer-no-link and the
# sanitizers). One target per reader of user files; scripts/fuzz.sh builds and runs them with a
# seed corpus from examples/ (docs/robustness.md).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TABOR_BUILD_FUZZERS needs clang (libFuzzer): apt-get install clang "
                      "(scripts/install_deps.sh fuzz), then configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
function(tabor_fuzzer name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE TABOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()
tabor_fuzzer(fuzz_scenario)
target_link_libraries(fuzz_scenario PRIVATE tabor::scenarios)
tabor_fuzzer(fuzz_checkpoint)
target_link_libraries(fuzz_checkpoint PRIVATE tabor::scenarios)
tabor_fuzzer(fuzz_campaign)
target_link_libraries(fuzz_campaign PRIVATE tabor::calibration)
# the FEM input reader needs no deal.II (only src/solver.cpp does): it is built here from its
# sources, so the fuzz build can leave the deal.II solver out
tabor_fuzzer(fuzz_fem_input ${PROJECT_SOURCE_DIR}/fem_reference/src/input.cpp ${PROJECT_SOURCE_DIR}/fem_reference/src/physics.cpp)
target_include_directories(fuzz_fem_input PRIVATE ${PROJECT_SOURCE_DIR}/fem_reference/include)
target_link_libraries(fuzz_fem_input PRIVATE tabor::laws tabor::core nlohmann_json::nlohmann_json)
