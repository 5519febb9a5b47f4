# clearstep::reports: HTML, CSV, JUnit and JSON writers. Not implemented yet (issue 5): an
# interface target forwarding verify, so the exported package already has its final shape.
add_library(clearstep_reports INTERFACE)
add_library(clearstep::reports ALIAS clearstep_reports)
set_target_properties(clearstep_reports PROPERTIES EXPORT_NAME reports)
target_link_libraries(clearstep_reports INTERFACE clearstep::verify)
install(TARGETS clearstep_reports EXPORT clearstepTargets)
