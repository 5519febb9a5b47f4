# clearstep::reports: writers for verification reports: HTML (self-contained, SVG plots, optional
# three.js 3D view), CSV, JUnit XML, JSON (+ schema report.schema.json). See reports/README.md.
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
# Where the HTML writer looks for three.js (installed by .ci/install-deps with npm into
# reports/third_party/node_modules; never committed), and where it is installed.
set(CLEARSTEP_THREE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/third_party/node_modules/three)
target_compile_definitions(clearstep_reports PRIVATE
  CLEARSTEP_REPORTS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  CLEARSTEP_REPORTS_REPO_DIR="${CMAKE_SOURCE_DIR}"
  CLEARSTEP_REPORTS_INSTALLED_THREE="${CMAKE_INSTALL_FULL_DATADIR}/clearstep/third_party/three.cjs")
install(TARGETS clearstep_reports EXPORT clearstepTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES report.schema.json DESTINATION ${CMAKE_INSTALL_DATADIR}/clearstep)
install(FILES ${CLEARSTEP_THREE_DIR}/build/three.cjs ${CLEARSTEP_THREE_DIR}/LICENSE
        DESTINATION ${CMAKE_INSTALL_DATADIR}/clearstep/third_party OPTIONAL)
