# GoogleTest suite. One executable per tests/<folder>/test_*.cpp, registered with ctest.
find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB_RECURSE TABOR_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp)
foreach(src ${TABOR_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  get_filename_component(dir ${src} DIRECTORY)
  get_filename_component(folder ${dir} NAME)
  if(folder STREQUAL "fem" AND NOT TARGET tabor_fem)
    continue()  # FEM tests need deal.II (TABOR_WITH_FEM)
  endif()
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${TABOR_WARNINGS})
  target_link_libraries(${name} PRIVATE tabor::scenarios GTest::gtest_main quadmath)
  if(folder STREQUAL "cli")
    target_link_libraries(${name} PRIVATE tabor_cli)  # tabor::cli::tabor_main, run in forked children
  endif()
  if(folder STREQUAL "calibration")
    target_link_libraries(${name} PRIVATE tabor::calibration)
  endif()
  if(TARGET tabor_verification AND folder STREQUAL "verification")
    target_link_libraries(${name} PRIVATE tabor_verification)
  endif()
  if(folder STREQUAL "fem" OR (TARGET tabor_fem AND folder STREQUAL "verification"))
    target_link_libraries(${name} PRIVATE tabor_fem)
  endif()
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE TABOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             TABOR_CLI="$<TARGET_FILE:tabor>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${folder})
endforeach()

# The 3-D patch solver (fem_reference/.../patch3d.hpp) is MPI-parallel: its test also runs under
# mpirun with 2 ranks, where FemPatch3dMpi compares the 2-rank solve with each rank's own.
if(TARGET test_fem_patch3d)
  find_program(TABOR_MPIEXEC NAMES mpirun mpiexec)
  if(TABOR_MPIEXEC)
    add_test(NAME FemPatch3dMpi.TwoRanks
             COMMAND ${TABOR_MPIEXEC} --allow-run-as-root --oversubscribe -np 2 $<TARGET_FILE:test_fem_patch3d> --gtest_filter=FemPatch3dMpi.*)
    set_tests_properties(FemPatch3dMpi.TwoRanks PROPERTIES LABELS fem)
  endif()
endif()

# The quick self-check of the gap diagnosis (docs/diagnosis.md): `tabor selfcheck --quick` runs
# its tiny presets live (about 300 runs, ~4 minutes on 2 cores) from an empty cache, and exits 0
# only when the null case and every withheld effect pass.
add_test(NAME Selfcheck.Quick
         COMMAND sh -c "rm -rf \"$1\" && \"$0\" selfcheck --quick --out \"$1\" --jobs 2 --quiet" $<TARGET_FILE:tabor> ${CMAKE_CURRENT_BINARY_DIR}/selfcheck_quick
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Selfcheck.Quick PROPERTIES LABELS calibration PROCESSORS 2 TIMEOUT 1200)
