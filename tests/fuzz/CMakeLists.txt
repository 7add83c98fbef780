# The fuzz targets, built two ways:
#  - preset "fuzz" (SUSPENSION_FUZZ: clang, -fsanitize=fuzzer,address,
#    undefined): libFuzzer programs, run by tools/fuzz on the corpus in
#    tests/fuzz/corpus/<target>; a crash it finds is kept there as a
#    regression input;
#  - every other build with tests: the same sources with replay_main.cpp,
#    as the tests fuzz_replay_<target>, which feed each corpus file once
#    (under the asan preset, sanitized), so the corpus is a test without
#    the clang build.
set(fuzz_targets fuzz_config_text fuzz_wire fuzz_stream_gate)
add_executable(fuzz_config_text fuzz_config_text.cpp)
target_link_libraries(fuzz_config_text PRIVATE suspension::config)

# The conversions alone: messages.cpp needs only the cores' plain types,
# so the cores themselves are not built for it.
add_executable(fuzz_wire fuzz_wire.cpp "${PROJECT_SOURCE_DIR}/services/messages/messages.cpp")
target_include_directories(fuzz_wire PRIVATE "${PROJECT_SOURCE_DIR}/services" "${PROJECT_SOURCE_DIR}/common")
target_link_libraries(fuzz_wire PRIVATE suspension::dds_types suspension::proto Eigen3::Eigen)

add_executable(fuzz_stream_gate fuzz_stream_gate.cpp)
target_link_libraries(fuzz_stream_gate PRIVATE suspension::bus)

foreach(t IN LISTS fuzz_targets)
  suspension_warnings(${t})
endforeach()
if(SUSPENSION_FUZZ)
  set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  foreach(t IN LISTS fuzz_targets)
    target_compile_options(${t} PRIVATE ${fuzz_flags})
    target_link_options(${t} PRIVATE ${fuzz_flags})
  endforeach()
  add_custom_target(fuzz_all DEPENDS ${fuzz_targets})
else()
  set(corpus "${CMAKE_CURRENT_SOURCE_DIR}/corpus")
  foreach(t IN LISTS fuzz_targets)
    target_sources(${t} PRIVATE replay_main.cpp)
    set(inputs "${corpus}/${t}")
    # The seeds tools/fuzz gives it besides its corpus.
    if(t STREQUAL "fuzz_config_text")
      list(APPEND inputs "${PROJECT_SOURCE_DIR}/deploy/config" "${PROJECT_SOURCE_DIR}/deploy/scenarios")
    endif()
    add_test(NAME fuzz_replay_${t} COMMAND ${t} ${inputs})
    set_tests_properties(fuzz_replay_${t} PROPERTIES LABELS unit TIMEOUT 120)
  endforeach()
endif()
