// A process that dies of a fatal signal says which, why and where, then
// dies of it as it would have without the report.

#include "node_support/crash_report.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace suspension::node {
namespace {

// A real SIGBUS as a mapped file gives it: the page beyond the file's end
// after the file was truncated.
[[noreturn]] void read_a_truncated_mapping() {
  install_crash_report("crash-report-test");
  char path[] = "/tmp/crash_report_test_XXXXXX";
  const int fd = ::mkstemp(path);
  if (fd < 0 || ::ftruncate(fd, 4096) != 0) std::_Exit(90);
  auto* page = static_cast<volatile char*>(::mmap(nullptr, 4096, PROT_READ, MAP_SHARED, fd, 0));
  if (page == MAP_FAILED || ::ftruncate(fd, 0) != 0) std::_Exit(91);
  ::unlink(path);
  std::printf("%d\n", page[0]);
  std::_Exit(92);
}

[[noreturn]] void dereference_null() {
  install_crash_report("crash-report-test");
  volatile int* nothing = nullptr;
  std::printf("%d\n", *nothing);
  std::_Exit(93);
}

TEST(CrashReportDeathTest, ABusErrorIsNamedWithItsCauseAndStackAndStaysABusError) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(read_a_truncated_mapping(), ::testing::KilledBySignal(SIGBUS),
              "crash-report-test \\[pid [0-9]+\\] died of BUS \\(signal 7\\), si_code BUS_ADRERR .*address 0x[0-9a-f]+"
              "\nstack .*\n.*crash_report_test");
}

TEST(CrashReportDeathTest, ASegmentationFaultNamesTheAddress) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(dereference_null(), ::testing::KilledBySignal(SIGSEGV),
              "died of SEGV \\(signal 11\\), si_code SEGV_MAPERR \\(address not mapped\\), address 0x0\n");
}

TEST(CrashReportDeathTest, AKillFromAnotherProcessNamesTheSender) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        install_crash_report("crash-report-test");
        ::kill(::getpid(), SIGABRT);
        std::_Exit(94);
      },
      ::testing::KilledBySignal(SIGABRT),
      "died of ABRT \\(signal 6\\), si_code SI_USER \\(sent by kill\\), from pid [0-9]+");
}

}  // namespace
}  // namespace suspension::node
