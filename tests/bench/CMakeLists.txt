# Benchmarks (Google Benchmark): speed is measured here, never asserted in tests.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: the benchmarks are not built")
  return()
endif()
add_executable(clearstep_bench bench_plan.cpp)
target_link_libraries(clearstep_bench PRIVATE clearstep::planner clearstep_warnings
                      benchmark::benchmark)
# The HRP-2 planning fixture is shared with the planner's tests.
target_include_directories(clearstep_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../planner)
target_compile_definitions(clearstep_bench PRIVATE
  CLEARSTEP_MESHES_DIR="${CLEARSTEP_SOURCE_MESHES_DIR}")

# verify() against a discrete boolean check and a naive dense distance check (bench_verify.cpp).
if(TARGET clearstep_verify)
  find_package(fcl REQUIRED)
  add_executable(clearstep_bench_verify bench_verify.cpp)
  target_link_libraries(clearstep_bench_verify PRIVATE clearstep::verify clearstep::planner fcl
                        clearstep_warnings benchmark::benchmark)
  target_include_directories(clearstep_bench_verify PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../planner
                             ${CMAKE_SOURCE_DIR}/verify/src)
  target_compile_definitions(clearstep_bench_verify PRIVATE
    CLEARSTEP_MESHES_DIR="${CLEARSTEP_SOURCE_MESHES_DIR}")
endif()
