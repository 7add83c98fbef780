#pragma once
// Child processes for multi-process tests: started with posix_spawn, killed
// and reaped on destruction so a failing test leaves nothing behind.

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
  // after alive() found it ended; -1 if it was never started).
  int wait();
  // As wait(), for at most `timeout`: nothing if the child is still running
  // then (it is left running: the caller says what it was doing).
  std::optional<int> wait_for(std::chrono::milliseconds timeout);

 private:
  static int code_of(int status);
  pid_t pid_ = -1;
  int exit_code_ = -1;
};

}  // namespace suspension::test
