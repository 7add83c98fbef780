# Tests with real Fast DDS participants in real processes. Each runs through
# tools/netns-run (suspension_dds_test): private network namespace and a
# private /dev/shm.

add_executable(dds_exchange_peer dds_exchange_peer.cpp)
target_link_libraries(dds_exchange_peer PRIVATE suspension::dds)
suspension_warnings(dds_exchange_peer)

add_executable(dds_exchange_test dds_exchange_test.cpp process.cpp)
target_link_libraries(dds_exchange_test PRIVATE suspension::dds GTest::gtest)
suspension_warnings(dds_exchange_test)

suspension_dds_test(dds_exchange
  COMMAND $<TARGET_FILE:dds_exchange_test> --peer $<TARGET_FILE:dds_exchange_peer>
  TIMEOUT 120)
