# clearstep::reports: writers for verification reports (JSON now; HTML, CSV, JUnit: issue 5).
file(GLOB CLEARSTEP_REPORTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(clearstep_reports ${CLEARSTEP_REPORTS_SOURCES})
add_library(clearstep::reports ALIAS clearstep_reports)
set_target_properties(clearstep_reports PROPERTIES EXPORT_NAME reports OUTPUT_NAME clearstep_reports)
target_include_directories(clearstep_reports PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(clearstep_reports
  PUBLIC clearstep::verify
  PRIVATE clearstep_warnings nlohmann_json::nlohmann_json)
install(TARGETS clearstep_reports EXPORT clearstepTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
