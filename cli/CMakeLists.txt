# The one `tabor` program: subcommands over the libraries, and the only place that starts the
# Python report renderers (report_scripts.hpp). The program is a library (tabor_cli:
# tabor::cli::tabor_main) and a one-line main, so that tests can run it in forked children.
add_library(tabor_cli STATIC program.cpp report_scripts.cpp)
target_compile_options(tabor_cli PRIVATE ${TABOR_WARNINGS})
target_include_directories(tabor_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tabor_cli PUBLIC tabor::calibration tabor::scenarios CLI11::CLI11)
# the default campaign of `tabor selfcheck` (examples/calibration/)
target_compile_definitions(tabor_cli PRIVATE TABOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET tabor_verification)
  target_link_libraries(tabor_cli PUBLIC tabor_verification)
  target_compile_definitions(tabor_cli PRIVATE TABOR_HAVE_VERIFY=1)
endif()
if(TARGET tabor_fem)
  target_link_libraries(tabor_cli PUBLIC tabor_fem)  # brings TABOR_HAVE_FEM
endif()
add_executable(tabor main.cpp)
target_compile_options(tabor PRIVATE ${TABOR_WARNINGS})
target_link_libraries(tabor PRIVATE tabor_cli)
install(TARGETS tabor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
