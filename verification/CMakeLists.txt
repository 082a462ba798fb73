# Verification: analytic references, SUNDIALS CVODE single-contact references, the DEM probe and
# the comparison harness behind `tabor verify`. Needs SUNDIALS (TABOR_WITH_SUNDIALS, default ON).
if(NOT TABOR_WITH_SUNDIALS)
  message(STATUS "Tabor: TABOR_WITH_SUNDIALS is OFF: no verification library, no `tabor verify`")
  return()
endif()
file(GLOB TABOR_VERIFICATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tabor_verification STATIC ${TABOR_VERIFICATION_SOURCES})
add_library(tabor::verification ALIAS tabor_verification)
set_target_properties(tabor_verification PROPERTIES EXPORT_NAME verification)
target_include_directories(tabor_verification PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(tabor_verification PRIVATE ${TABOR_WARNINGS})
target_link_libraries(tabor_verification PUBLIC tabor::dem tabor::scenarios SUNDIALS::cvode)  # scenarios: the bulk time-step case
if(TARGET tabor_fem)
  target_link_libraries(tabor_verification PUBLIC tabor_fem)  # the FEM cases (cases_fem.cpp; TABOR_HAVE_FEM)
endif()
install(TARGETS tabor_verification EXPORT TaborTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# the coupling cases read the FEM tables shipped in data/fem_tables/ (cases_coupling.cpp)
target_compile_definitions(tabor_verification PRIVATE TABOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
