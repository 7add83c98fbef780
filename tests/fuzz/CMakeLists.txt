# libFuzzer targets (preset "fuzz": clang, -fsanitize=fuzzer,address,undefined).
# Run by tools/fuzz on the corpus in tests/fuzz/corpus/<target>; a crash it
# finds is kept there as a regression input.
set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)

add_executable(fuzz_config_text fuzz_config_text.cpp)
target_link_libraries(fuzz_config_text PRIVATE suspension::config)

# The conversions alone: messages.cpp needs only the cores' plain types,
# so the cores themselves are not built for it.
add_executable(fuzz_wire fuzz_wire.cpp "${PROJECT_SOURCE_DIR}/services/messages/messages.cpp")
target_include_directories(fuzz_wire PRIVATE "${PROJECT_SOURCE_DIR}/services" "${PROJECT_SOURCE_DIR}/common")
target_link_libraries(fuzz_wire PRIVATE suspension::dds_types suspension::proto Eigen3::Eigen)

add_executable(fuzz_stream_gate fuzz_stream_gate.cpp)
target_link_libraries(fuzz_stream_gate PRIVATE suspension::bus)

set(fuzz_targets fuzz_config_text fuzz_wire fuzz_stream_gate)
foreach(t IN LISTS fuzz_targets)
  target_compile_options(${t} PRIVATE ${fuzz_flags})
  target_link_options(${t} PRIVATE ${fuzz_flags})
  suspension_warnings(${t})
endforeach()
add_custom_target(fuzz_all DEPENDS ${fuzz_targets})
