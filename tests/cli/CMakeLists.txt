# Command-line programs as a user runs them.
add_test(NAME sim_cli COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/sim_cli_test.sh" $<TARGET_FILE:suspension-sim>
                              "${SUSPENSION_DEPLOY_DIR}")
set_tests_properties(sim_cli PROPERTIES LABELS cli TIMEOUT 120)
