# The `clearstep` command line.
file(GLOB CLEARSTEP_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(clearstep ${CLEARSTEP_CLI_SOURCES})
target_link_libraries(clearstep PRIVATE clearstep::reports clearstep_warnings CLI11::CLI11
                      nlohmann_json::nlohmann_json)
target_compile_definitions(clearstep PRIVATE
  CLEARSTEP_SOURCE_MESHES_DIR="${CLEARSTEP_SOURCE_MESHES_DIR}"
  CLEARSTEP_INSTALL_MESHES_DIR="${CLEARSTEP_INSTALL_MESHES_DIR}"
  CLEARSTEP_VERSION="${PROJECT_VERSION}")
install(TARGETS clearstep RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
