# The tiers of docs/architecture.md on the build: what the algorithm and
# core targets link and include (no DDS; neither core the other's).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME architecture_tiers
         COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/check_tiers.py" "${PROJECT_BINARY_DIR}")
set_tests_properties(architecture_tiers PROPERTIES LABELS docs TIMEOUT 60)
