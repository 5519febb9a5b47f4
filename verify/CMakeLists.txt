# clearstep::verify: certified verification and repair (issue 4; an interface target until then)
# and the `clearstep` command line (verify/cli).
add_library(clearstep_verify INTERFACE)
add_library(clearstep::verify ALIAS clearstep_verify)
set_target_properties(clearstep_verify PROPERTIES EXPORT_NAME verify)
target_link_libraries(clearstep_verify INTERFACE clearstep::planner)
install(TARGETS clearstep_verify EXPORT clearstepTargets)

add_subdirectory(cli)
