#pragma once
// Child processes for multi-process tests: started with posix_spawn, killed
// and reaped on destruction so a failing test leaves nothing behind, and
// never waited on past the test's deadline.

#include <sys/types.h>
#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace suspension::test {

class ChildProcess {
 public:
  // `log_path`: the child's stdout and stderr go there (appended); empty:
  // inherited.
  explicit ChildProcess(const std::vector<std::string>& argv, const std::string& log_path = "");
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  bool running() const { return pid_ > 0; }
  void kill(int signal);
  // Still running (not exited, not killed)?
  bool alive();
  // Waits for the child; returns its exit code, or 128 + signal (also
  // after alive() found it ended; -1 if it was never started). A child
  // still running at the test's deadline (test_deadline()) fails the
  // test, naming it and what its threads wait on; it is sent SIGABRT (a
  // service writes its stack to its log: node_support/crash_report.h), then
  // SIGKILL, and its code is returned.
  int wait();
  // As wait(), for at most `timeout`: nothing if the child is still running
  // then (it is left running: the caller says what it was doing).
  std::optional<int> wait_for(std::chrono::milliseconds timeout);

 private:
  static int code_of(int status);
  int reap();            // waitpid without a deadline
  std::string command_;  // argv, for messages
  pid_t pid_ = -1;
  int exit_code_ = -1;
};

// Until when this test waits on its children: 20 s before ctest's TIMEOUT
// of the test (SUSPENSION_TEST_TIMEOUT_S, set by suspension_dds_test and
// the other integration entries), so the test says which child hung before
// ctest kills it and everything with it silently; 600 s from the start
// when run without it.
std::chrono::steady_clock::time_point test_deadline();

// What the kernel says each thread of a process waits on (/proc/PID/task/
// TID: name, state R running or S sleeping, wchan, the system call and its
// arguments), one line per thread, for a failure message.
std::string threads_of(pid_t pid);

}  // namespace suspension::test
