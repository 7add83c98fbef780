cmake_minimum_required(VERSION 3.25)
project(mechatronic_suspension VERSION 0.1.0 LANGUAGES CXX)

# Fischer & Isermann (2004) mechatronic suspension as a distributed vehicle
# service. See docs/architecture.md for the shape and README.md for use.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SUSPENSION_WERROR "Treat warnings in project code as errors (CI)" OFF)
option(SUSPENSION_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(SUSPENSION_TSAN "Build with ThreadSanitizer" OFF)
option(SUSPENSION_BUILD_TESTS "Build the test suite" ON)
option(SUSPENSION_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(SUSPENSION_FUZZ "Build the libFuzzer targets (clang; preset fuzz)" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(ProjectWarnings)
include(GNUInstallDirs)

if(SUSPENSION_SANITIZE)
  # Applied to everything, generated code included: a sanitizer must see the
  # whole process to be worth running.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(SUSPENSION_TSAN)
  if(SUSPENSION_SANITIZE)
    message(FATAL_ERROR "SUSPENSION_TSAN and SUSPENSION_SANITIZE cannot be combined")
  endif()
  # Our code and the generated types; Debian's Fast DDS is not instrumented,
  # but its locks are pthread's, which ThreadSanitizer intercepts.
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
# Instrumented binaries run several times slower: the tests whose checks are
# real-time deadlines at 1 kHz are left out of such builds (tests/).
if(SUSPENSION_SANITIZE OR SUSPENSION_TSAN)
  set(SUSPENSION_INSTRUMENTED ON)
else()
  set(SUSPENSION_INSTRUMENTED OFF)
endif()

if(SUSPENSION_FUZZ)
  # Coverage and sanitizers for everything a fuzz target reaches; the
  # targets themselves link libFuzzer's main (tests/fuzz).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Protobuf REQUIRED)
find_package(spdlog REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# sd_notify (readiness, watchdog) and the journal's log sink.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

find_program(FASTDDSGEN fastddsgen REQUIRED)

# Where the source tree's deploy/ material is, for tests and tools run from
# the build tree.
set(SUSPENSION_DEPLOY_DIR "${CMAKE_CURRENT_SOURCE_DIR}/deploy")
set(SUSPENSION_NETNS_RUN "${CMAKE_CURRENT_SOURCE_DIR}/tools/netns-run")

if(SUSPENSION_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(SuspensionTesting)
endif()

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(services)
add_subdirectory(tools)
if(SUSPENSION_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(SUSPENSION_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Deployment material next to the binaries (each program installs itself):
# profiles, vehicle configurations, scenarios under share/suspension (where
# the default profile is looked for), the systemd units, the IDL.
install(DIRECTORY deploy/dds deploy/config deploy/scenarios DESTINATION ${CMAKE_INSTALL_DATADIR}/suspension)
install(FILES deploy/systemd/suspension-corner@.service deploy/systemd/suspension-supervisor.service
              deploy/systemd/suspension-discovery-server.service
        DESTINATION lib/systemd/system)
install(FILES deploy/systemd/suspension.default DESTINATION ${CMAKE_INSTALL_DATADIR}/suspension/systemd)
install(FILES deploy/sysctl/90-suspension.conf DESTINATION ${CMAKE_INSTALL_PREFIX}/lib/sysctl.d)
install(DIRECTORY idl/dds/ DESTINATION ${CMAKE_INSTALL_DATADIR}/suspension/idl FILES_MATCHING PATTERN "*.idl")
install(FILES README.md LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs DESTINATION ${CMAKE_INSTALL_DOCDIR} FILES_MATCHING PATTERN "*.md")

# The topic types and catalog as a CMake package, for another vehicle
# domain's code: find_package(SuspensionTopics) gives suspension::topic_types
# (the generated IDL types) and suspension::topics (names and QoS,
# <suspension_dds/topic_catalog.h>). Example: deploy/examples/other-domain.
include(CMakePackageConfigHelpers)
install(TARGETS suspension_dds_types suspension_topics EXPORT SuspensionTopicsTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT SuspensionTopicsTargets NAMESPACE suspension::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/SuspensionTopics)
configure_package_config_file(cmake/SuspensionTopicsConfig.cmake.in
  "${PROJECT_BINARY_DIR}/SuspensionTopicsConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/SuspensionTopics)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/SuspensionTopicsConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/SuspensionTopicsConfig.cmake"
              "${PROJECT_BINARY_DIR}/SuspensionTopicsConfigVersion.cmake"
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/SuspensionTopics)

# What every tier links, for the check that keeps the tiers apart
# (tests/architecture).
include(DependencyReport)
suspension_dependency_report("${PROJECT_BINARY_DIR}/target_dependencies.txt"
  suspension_bus suspension_files suspension_mcap suspension_dynamics suspension_vehicle_params suspension_estimation
  suspension_estimation_config suspension_control_config suspension_corner_snapshot
  suspension_control suspension_diagnosis suspension_interfaces suspension_corner_core suspension_supervisor_core
  suspension_messages suspension_corner_node suspension_supervisor_node suspension-corner suspension-supervisor)
