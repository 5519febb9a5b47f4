# clearstep::verify: certified verification and repair; verify/cli holds the `clearstep` tool.
find_package(fcl REQUIRED)
file(GLOB CLEARSTEP_VERIFY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(clearstep_verify ${CLEARSTEP_VERIFY_SOURCES})
add_library(clearstep::verify ALIAS clearstep_verify)
set_target_properties(clearstep_verify PROPERTIES EXPORT_NAME verify OUTPUT_NAME clearstep_verify)
target_include_directories(clearstep_verify PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(clearstep_verify
  PUBLIC clearstep::planner
  PRIVATE clearstep_warnings fcl CGAL::CGAL)
target_compile_definitions(clearstep_verify PRIVATE CLEARSTEP_VERSION="${PROJECT_VERSION}")
install(TARGETS clearstep_verify EXPORT clearstepTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

add_subdirectory(cli)
