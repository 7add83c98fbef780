# Command-line programs as a user runs them.
add_test(NAME sim_cli COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/sim_cli_test.sh" $<TARGET_FILE:suspension-sim>
                              "${SUSPENSION_DEPLOY_DIR}")
set_tests_properties(sim_cli PROPERTIES LABELS cli TIMEOUT 120)

# Every program's command line: --version, --help, usage errors, --opt=value
# (in a namespace: the monitor looks for a vehicle).
suspension_dds_test(programs_cli
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/programs_cli_test.sh" "${PROJECT_BINARY_DIR}" "${SUSPENSION_DEPLOY_DIR}"
  LABELS cli TIMEOUT 120)

# Another domain's code built against the installed package, talking to the
# installed services (a real install into a temporary prefix). Not under the
# sanitizers: the installed libraries are instrumented and the example is
# not, and both this and the demo are real-time runs the sanitized binaries
# cannot keep (as the kill tests, tests/integration).
if(NOT SUSPENSION_INSTRUMENTED)
suspension_dds_test(other_domain_package
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/other_domain_test.sh" "${PROJECT_BINARY_DIR}" "${PROJECT_SOURCE_DIR}"
          "${CMAKE_CURRENT_BINARY_DIR}/other_domain"
  LABELS cli TIMEOUT 300)
# Real time: nothing else on the two cores meanwhile.
set_tests_properties(other_domain_package PROPERTIES RUN_SERIAL TRUE)

# The README's demo command, shortened (an 8 s scenario), checked for content;
# then Ctrl-C and a killed corner. Real time: alone on the cores.
suspension_dds_test(demo
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/demo_test.sh" "${PROJECT_BINARY_DIR}" "${PROJECT_SOURCE_DIR}"
          "${CMAKE_CURRENT_BINARY_DIR}/demo"
  LABELS cli TIMEOUT 300)
set_tests_properties(demo PROPERTIES RUN_SERIAL TRUE)
endif()
