# clearstep::geometry: math types, predicates, meshes, robot model, kinematics, leg IK, profile.
file(GLOB CLEARSTEP_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(clearstep_geometry ${CLEARSTEP_GEOMETRY_SOURCES})
add_library(clearstep::geometry ALIAS clearstep_geometry)
set_target_properties(clearstep_geometry PROPERTIES EXPORT_NAME geometry OUTPUT_NAME clearstep_geometry)
target_include_directories(clearstep_geometry PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(clearstep_geometry
  PUBLIC Eigen3::Eigen
  PRIVATE clearstep_warnings clearstep_optimize assimp::assimp ${urdfdom_LIBRARIES} ${TINYXML_LIBRARY} CGAL::CGAL nlohmann_json::nlohmann_json
          Qhull::qhull_r)
target_include_directories(clearstep_geometry SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS} ${TINYXML_INCLUDE_DIR})
install(TARGETS clearstep_geometry EXPORT clearstepTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(CLEARSTEP_BUILD_TOOLS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/make_hrp2_model.cpp)
  # Generates the bundled HRP-2 model (meshes/hrp2) from its parameter file.
  add_executable(clearstep_make_hrp2 tools/make_hrp2_model.cpp)
  target_link_libraries(clearstep_make_hrp2 PRIVATE clearstep::geometry clearstep_warnings nlohmann_json::nlohmann_json)
endif()
