# libFuzzer targets (CLEARSTEP_FUZZ=ON, clang): one per reader. .ci/fuzz builds and runs them.
set(CLEARSTEP_FUZZ_TARGETS plan_json obstacle_json plan_csv urdf mesh)
add_custom_target(clearstep_fuzz)
foreach(name IN LISTS CLEARSTEP_FUZZ_TARGETS)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE clearstep::planner clearstep_warnings)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE
    CLEARSTEP_MESHES_DIR="${CLEARSTEP_SOURCE_MESHES_DIR}"
    CLEARSTEP_FUZZ_URDF_ROOT="${CMAKE_SOURCE_DIR}/tests/bad_inputs/urdf")
  add_dependencies(clearstep_fuzz fuzz_${name})
endforeach()
