include(GoogleTest)

# A gtest binary without DDS, each TEST registered with ctest. Labels say
# what a test is (tools/check and ctest -L select by them):
#   unit    one library or core, directly, in one process, no DDS
#   system  closed-loop quality against the issues' targets, in the simulator
#   dds     starts DDS participants (always in a private namespace, below)
#   cli     runs the programs as a user does
#   docs    the documents against the code
# LABEL defaults to unit. TIMEOUT (seconds, default 1500) for the closed-loop
# system tests, which run dozens of simulations and take minutes under the
# sanitizers.
function(suspension_unit_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT;LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 1500)
  endif()
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  suspension_warnings(${name})
  gtest_discover_tests(${name}
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
    PROPERTIES LABELS ${ARG_LABEL} TIMEOUT ${ARG_TIMEOUT}
    DISCOVERY_TIMEOUT 30)
endfunction()

# A test that starts DDS participants. It always runs through tools/netns-run:
# a private network namespace with only `lo` up and a private tmpfs on
# /dev/shm, so it can neither leak discovery onto a real interface nor meet
# (or be confused by) shared-memory segments of any other test or process.
# See docs/dds.md, "Namespaces and shared memory".
function(suspension_dds_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "COMMAND;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_test(NAME ${name} COMMAND "${SUSPENSION_NETNS_RUN}" ${ARG_COMMAND})
  set_tests_properties(${name} PROPERTIES
    LABELS "dds;${ARG_LABELS}"
    TIMEOUT ${ARG_TIMEOUT}
    # SUSPENSION_TEST_TIMEOUT_S: the test's children are waited on until
    # shortly before it (tests/integration/process.h, test_deadline()).
    ENVIRONMENT "SUSPENSION_DEPLOY_DIR=${SUSPENSION_DEPLOY_DIR};SUSPENSION_TEST_TIMEOUT_S=${ARG_TIMEOUT}")
endfunction()
