# Google Benchmark programs: speed is measured here, never by timed tests.
find_package(benchmark REQUIRED)

add_executable(bench_dynamics bench_dynamics.cpp)
target_link_libraries(bench_dynamics PRIVATE suspension::sim benchmark::benchmark)
target_compile_definitions(bench_dynamics PRIVATE SUSPENSION_DEPLOY_DIR="${SUSPENSION_DEPLOY_DIR}")
suspension_warnings(bench_dynamics)

add_executable(bench_estimation bench_estimation.cpp)
target_link_libraries(bench_estimation PRIVATE suspension::estimation benchmark::benchmark)
suspension_warnings(bench_estimation)

add_executable(bench_control bench_control.cpp)
target_link_libraries(bench_control PRIVATE suspension::control suspension::corner_core benchmark::benchmark)
target_compile_definitions(bench_control PRIVATE SUSPENSION_DEPLOY_DIR="${SUSPENSION_DEPLOY_DIR}")
suspension_warnings(bench_control)

# The raw round trip next to which tools/bench/distributed-loop reports the
# real loop's.
add_executable(dds_pingpong dds_pingpong.cpp)
target_link_libraries(dds_pingpong PRIVATE suspension::dds)
suspension_warnings(dds_pingpong)

# The host's own timer lateness at 1 kHz: the floor under the loop's figure.
add_executable(timer_jitter timer_jitter.cpp)
suspension_warnings(timer_jitter)

add_executable(bench_diagnosis bench_diagnosis.cpp)
target_link_libraries(bench_diagnosis PRIVATE suspension::diagnosis suspension::supervisor_core benchmark::benchmark)
target_compile_definitions(bench_diagnosis PRIVATE SUSPENSION_DEPLOY_DIR="${SUSPENSION_DEPLOY_DIR}")
suspension_warnings(bench_diagnosis)
