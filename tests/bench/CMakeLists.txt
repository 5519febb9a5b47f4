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
