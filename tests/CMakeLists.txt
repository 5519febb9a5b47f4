find_package(GTest REQUIRED)
include(GoogleTest)

# Where tests find data: the bundled models, and the third-party models in ../shared/models
# (present in CI; tests that need them skip with a visible message where absent).
set(CLEARSTEP_SHARED_MODELS_DIR "${CMAKE_SOURCE_DIR}/../shared/models" CACHE PATH
    "Third-party robot models used by tests")

# Per-test time limit (s); the sanitizer builds raise it (instrumented code runs several times
# slower).
set(CLEARSTEP_TEST_TIMEOUT 600 CACHE STRING "ctest time limit per test, s")

# One test executable per module: tests/<module>/*.cpp.
function(clearstep_module_tests module)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(NOT sources)
    return()
  endif()
  set(target clearstep_${module}_tests)
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE ${ARGN} clearstep_warnings GTest::gtest GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
    CLEARSTEP_MESHES_DIR="${CLEARSTEP_SOURCE_MESHES_DIR}"
    CLEARSTEP_SHARED_MODELS_DIR="${CLEARSTEP_SHARED_MODELS_DIR}"
    CLEARSTEP_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    CLEARSTEP_BINARY_DIR="${CMAKE_BINARY_DIR}"
    CLEARSTEP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${CLEARSTEP_TEST_TIMEOUT})
endfunction()

clearstep_module_tests(geometry clearstep::geometry)
clearstep_module_tests(planner clearstep::planner)
clearstep_module_tests(verify clearstep::verify)
clearstep_module_tests(reports clearstep::reports)

add_subdirectory(consumer_check)

# The verifier's tests also exercise its private pieces (verify/src/*.h) directly.
if(TARGET clearstep_verify_tests)
  find_package(fcl REQUIRED)
  target_include_directories(clearstep_verify_tests PRIVATE ${CMAKE_SOURCE_DIR}/verify/src)
  target_link_libraries(clearstep_verify_tests PRIVATE fcl nlohmann_json::nlohmann_json)
  # The bad-input corpus (test_bad_inputs.cpp) runs the command line.
  add_dependencies(clearstep_verify_tests clearstep)
endif()
add_subdirectory(bench)
