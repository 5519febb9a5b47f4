# clearstep::planner: obstacle, feasibility, polynomials, the step-over planner, Plan files.
file(GLOB CLEARSTEP_PLANNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(clearstep_planner ${CLEARSTEP_PLANNER_SOURCES})
add_library(clearstep::planner ALIAS clearstep_planner)
set_target_properties(clearstep_planner PROPERTIES EXPORT_NAME planner OUTPUT_NAME clearstep_planner)
target_include_directories(clearstep_planner PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# nlohmann_json is found by the root CMakeLists.txt; NLopt (the feasibility analysis) here.
find_package(NLopt REQUIRED)
target_link_libraries(clearstep_planner
  PUBLIC clearstep::geometry
  PRIVATE clearstep_warnings clearstep_optimize nlohmann_json::nlohmann_json NLopt::nlopt)
install(TARGETS clearstep_planner EXPORT clearstepTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
