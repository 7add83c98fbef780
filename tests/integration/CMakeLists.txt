# Tests with real Fast DDS participants in real processes. Each runs through
# tools/netns-run (suspension_dds_test): private network namespace and a
# private /dev/shm.

# The children's own helper (process.h): no DDS.
suspension_unit_test(process_test SOURCES process_test.cpp process.cpp TIMEOUT 60)

add_executable(dds_exchange_peer dds_exchange_peer.cpp)
target_link_libraries(dds_exchange_peer PRIVATE suspension::dds)
suspension_warnings(dds_exchange_peer)

add_executable(dds_exchange_test dds_exchange_test.cpp process.cpp)
target_link_libraries(dds_exchange_test PRIVATE suspension::dds GTest::gtest)
suspension_warnings(dds_exchange_test)

suspension_dds_test(dds_exchange
  COMMAND $<TARGET_FILE:dds_exchange_test> --peer $<TARGET_FILE:dds_exchange_peer>
  TIMEOUT 120)

# The distributed system: every service a process, this test a monitor.
# One ctest entry per case, so each gets its own namespace and /dev/shm
# (a SIGKILLed process leaves segments behind: docs/dds.md, "Namespaces and shared memory").
add_executable(distributed_test distributed_test.cpp process.cpp)
target_link_libraries(distributed_test PRIVATE suspension::dds suspension::sim GTest::gtest)
suspension_warnings(distributed_test)
add_dependencies(distributed_test suspension-corner suspension-supervisor suspension-sim suspension-monitor)
set(distributed_cases LockstepRunReproducesTheInProcessRun
                      LockstepGivesUpNamingACornerThatStoppedAnswering
                      BadInputOnTheWireIsRefusedCountedAndBecomesAFault
                      BadSupervisorCommandsAreRefusedCountedAndChangeNothing
                      CorruptOrMismatchedSnapshotIsReportedAndIgnored
                      StoppedVehicleReportsWhatRanAndLeavesCleanly
                      MultiEcuUnicastLockstepRunEqualsTheSingleHostRun
                      MultiEcuDiscoveryServerLockstepRunEqualsTheSingleHostRun
                      ForceBalanceOverDdsIsolatesAWornDamperAsInProcess)
# The two whose checks are real-time deadlines (a lost corner within the
# lease, corners back in normal control within seconds) assume a 1 kHz loop
# the sanitized binaries cannot keep on two cores (measured: the corners fall
# back to local control for lack of timely supervisor demands). Under the
# sanitizers the other three still run every process sanitized.
# The monitor's real-time run likewise (measured under ASan: the vehicle at
# 9.4 s of its 16 s after 13 s of wall clock, every corner with sample gaps).
if(NOT SUSPENSION_INSTRUMENTED)
  list(APPEND distributed_cases MonitorSaysWhenNothingIsThereAndALateOneSeesTheCurrentState
                                KilledCornerIsLostDegradedFailsSafeAndComesBackWithItsEstimates
                                KilledSupervisorLeavesTheCornersOnLocalControlUntilItIsBack
                                BadDamperCommandsAreRefusedCountedByTheVehicle
                                FaultMemorySurvivesAKillAndIsClearedThroughTheMonitor
                                KilledSupervisorAndCornerComeBackWithWhatTheyLearned
                                # Secured lockstep is 2.4x slower than plain
                                # (docs/security.md); not run sanitized.
                                MultiEcuSecuredLockstepRunEqualsTheSingleHostRun)
endif()
foreach(case IN LISTS distributed_cases)
  suspension_dds_test(Distributed.${case}
    COMMAND $<TARGET_FILE:distributed_test> --bin ${PROJECT_BINARY_DIR} --deploy ${PROJECT_SOURCE_DIR}/deploy
            --out ${CMAKE_CURRENT_BINARY_DIR}/distributed --gtest_filter=Distributed.${case}
    TIMEOUT 300)
  # Real-time runs: nothing else on the two cores meanwhile.
  set_tests_properties(Distributed.${case} PROPERTIES RUN_SERIAL TRUE)
endforeach()

# The bus under loss (issue 22): tools/netns-run drops the share given in
# SUSPENSION_LOSS_PERCENT of the UDP datagrams on the namespace's loopback.
# Real time at 10 %; lockstep at 5 % (bit-exact, about 24 s; 1, 10 and 20 %
# by hand: docs/robustness.md, "Loss").
if(NOT SUSPENSION_INSTRUMENTED)
  suspension_dds_test(Distributed.LockstepUnder5PercentLoss
    COMMAND $<TARGET_FILE:distributed_test> --bin ${PROJECT_BINARY_DIR} --deploy ${PROJECT_SOURCE_DIR}/deploy
            --out ${CMAKE_CURRENT_BINARY_DIR}/distributed
            --gtest_filter=Distributed.LockstepUnderLossReproducesTheInProcessRun
    TIMEOUT 300)
  set_tests_properties(Distributed.LockstepUnder5PercentLoss PROPERTIES
    ENVIRONMENT "SUSPENSION_DEPLOY_DIR=${SUSPENSION_DEPLOY_DIR};SUSPENSION_LOSS_PERCENT=5;SUSPENSION_TEST_TIMEOUT_S=300")
  suspension_dds_test(Distributed.RealTimeUnder10PercentLoss
    COMMAND $<TARGET_FILE:distributed_test> --bin ${PROJECT_BINARY_DIR} --deploy ${PROJECT_SOURCE_DIR}/deploy
            --out ${CMAKE_CURRENT_BINARY_DIR}/distributed
            --gtest_filter=Distributed.RealTimeUnderLossDeclaresNoHealthyCornerLost
    TIMEOUT 300)
  set_tests_properties(Distributed.RealTimeUnder10PercentLoss PROPERTIES RUN_SERIAL TRUE
    ENVIRONMENT "SUSPENSION_DEPLOY_DIR=${SUSPENSION_DEPLOY_DIR};SUSPENSION_LOSS_PERCENT=10;SUSPENSION_TEST_TIMEOUT_S=300")
endif()

# Ten corner restarts in one real-time run (issue 22), no false alarm:
# tools/restart-soak makes its own namespace (about 45 s; a clean stop
# instead of SIGKILL by hand: docs/robustness.md, "Ten corner restarts").
if(NOT SUSPENSION_INSTRUMENTED)
  add_test(NAME Distributed.TenCornerRestartsRaiseNoFalseAlarm
    COMMAND ${PROJECT_SOURCE_DIR}/tools/restart-soak --bin ${PROJECT_BINARY_DIR}
            --out ${CMAKE_CURRENT_BINARY_DIR}/restart_soak)
  set_tests_properties(Distributed.TenCornerRestartsRaiseNoFalseAlarm PROPERTIES
    LABELS "dds" TIMEOUT 180 RUN_SERIAL TRUE)
endif()

# Under a service manager (issue 27): sd_notify's READY, WATCHDOG and
# STOPPING reach a listener in the test, as systemd's would.
add_executable(service_manager_test service_manager_test.cpp process.cpp)
target_link_libraries(service_manager_test PRIVATE GTest::gtest)
suspension_warnings(service_manager_test)
add_dependencies(service_manager_test suspension-corner suspension-supervisor)
suspension_dds_test(ServiceManager
  COMMAND $<TARGET_FILE:service_manager_test> --bin ${PROJECT_BINARY_DIR} --deploy ${PROJECT_SOURCE_DIR}/deploy
          --out ${CMAKE_CURRENT_BINARY_DIR}/service_manager
  TIMEOUT 120)

# A participant that has it wrong (issue 22): its own program from the IDL's
# types and plain Fast DDS, none of the project's DDS code.
add_executable(hostile_peer hostile_peer.cpp)
target_link_libraries(hostile_peer PRIVATE suspension::dds_types fastrtps fastcdr)
suspension_warnings(hostile_peer)

# Real time in every run (commands in period against a baseline): not under
# the sanitizers, which cannot keep a 1 kHz loop on two cores (as the kill
# tests above).
if(NOT SUSPENSION_INSTRUMENTED)
add_executable(hostile_bus_test hostile_bus_test.cpp process.cpp)
target_link_libraries(hostile_bus_test PRIVATE suspension::sim GTest::gtest nlohmann_json::nlohmann_json)
suspension_warnings(hostile_bus_test)
add_dependencies(hostile_bus_test hostile_peer suspension-corner suspension-supervisor suspension-sim
                 suspension-monitor)
suspension_dds_test(HostileBus
  COMMAND $<TARGET_FILE:hostile_bus_test> --bin ${PROJECT_BINARY_DIR} --deploy ${PROJECT_SOURCE_DIR}/deploy
          --peer $<TARGET_FILE:hostile_peer> --out ${CMAKE_CURRENT_BINARY_DIR}/hostile_bus
  TIMEOUT 400)
set_tests_properties(HostileBus PROPERTIES RUN_SERIAL TRUE)
endif()

# The secured bus (issue 23): deploy/dds/secure.xml with tools/pki's key
# material, lockstep (no real time needed).
add_executable(secure_bus_test secure_bus_test.cpp process.cpp)
target_link_libraries(secure_bus_test PRIVATE suspension::sim GTest::gtest)
suspension_warnings(secure_bus_test)
add_dependencies(secure_bus_test hostile_peer suspension-corner suspension-supervisor suspension-sim)
set(secure_cases AnInsiderMayWriteAndReadOnlyWhatItsRoleAllows ACornerWithKeyMaterialThatDoesNotHoldRefusesToStartNamingTheFile)
# Secured lockstep is 2.4x slower than plain (docs/security.md): not run
# sanitized.
if(NOT SUSPENSION_INSTRUMENTED)
  list(APPEND secure_cases LockstepRunReproducesTheInProcessRunWhileAnOutsiderForges)
endif()
foreach(case IN LISTS secure_cases)
  suspension_dds_test(SecureBus.${case}
    COMMAND $<TARGET_FILE:secure_bus_test> --bin ${PROJECT_BINARY_DIR} --deploy ${PROJECT_SOURCE_DIR}/deploy
            --out ${CMAKE_CURRENT_BINARY_DIR}/secure_bus --peer $<TARGET_FILE:hostile_peer>
            --pki ${PROJECT_SOURCE_DIR}/tools/pki --gtest_filter=SecureBus.${case}
    TIMEOUT 300)
endforeach()

# Recordings (issue 26): suspension-sim --record, suspension-record beside
# a lockstep and a real-time vehicle, suspension-replay --rerun-corner;
# each file read by tests/recording/check_mcap.mjs (Node.js and the npm
# packages of tools/install-deps), an MCAP reader that is not ours.
add_executable(recording_test recording_test.cpp process.cpp)
target_link_libraries(recording_test PRIVATE suspension::sim suspension::mcap GTest::gtest nlohmann_json::nlohmann_json)
suspension_warnings(recording_test)
add_dependencies(recording_test suspension-corner suspension-supervisor suspension-sim suspension-record
                 suspension-replay)
set(recording_args --bin ${PROJECT_BINARY_DIR} --deploy ${PROJECT_SOURCE_DIR}/deploy
                   --out ${CMAKE_CURRENT_BINARY_DIR}/recording
                   --checker ${PROJECT_SOURCE_DIR}/tests/recording/check_mcap.mjs)
foreach(case SimulationRecordingHoldsWhatTheSimulatorSentAndReRunsBitForBit BadInputIsRefusedNamingWhat)
  add_test(NAME Recording.${case} COMMAND recording_test ${recording_args} --gtest_filter=Recording.${case})
  set_tests_properties(Recording.${case} PROPERTIES LABELS cli TIMEOUT 300 ENVIRONMENT SUSPENSION_TEST_TIMEOUT_S=300)
endforeach()
set(recording_dds_cases DdsLockstepRecordingIsCompleteAndReRunsEveryCornerBitForBit
                        DdsReplayPublishesTheRecordingBackOnItsTopics)
if(NOT SUSPENSION_INSTRUMENTED)
  list(APPEND recording_dds_cases DdsLateRecorderHasTheLatchedStateAndAKilledOneLeavesAReadableFile)
endif()
foreach(case IN LISTS recording_dds_cases)
  suspension_dds_test(Recording.${case}
    COMMAND $<TARGET_FILE:recording_test> ${recording_args} --gtest_filter=Recording.${case}
    TIMEOUT 300)
  set_tests_properties(Recording.${case} PROPERTIES RUN_SERIAL TRUE)
endforeach()
