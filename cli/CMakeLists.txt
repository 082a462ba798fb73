# The one `tabor` program: subcommands over the libraries, and the only place that starts the
# Python report renderers (report_scripts.hpp).
add_executable(tabor main.cpp report_scripts.cpp)
target_compile_options(tabor PRIVATE ${TABOR_WARNINGS})
target_link_libraries(tabor PRIVATE tabor::calibration tabor::scenarios CLI11::CLI11)
install(TARGETS tabor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET tabor_verification)
  target_link_libraries(tabor PRIVATE tabor_verification)
  target_compile_definitions(tabor PRIVATE TABOR_HAVE_VERIFY=1)
endif()
if(TARGET tabor_fem)
  target_link_libraries(tabor PRIVATE tabor_fem)  # brings TABOR_HAVE_FEM
endif()
