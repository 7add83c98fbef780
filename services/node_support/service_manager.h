#pragma once
// The service manager's side of a service, in systemd's sd_notify protocol:
// READY=1 once the service is up, WATCHDOG=1 from the loop's own progress
// (so a loop that hangs stops feeding it and systemd restarts the service,
// `WatchdogSec=` in the units), STOPPING=1 at the stop. Without
// NOTIFY_SOCKET in the environment (not under systemd, or a unit that is not
// Type=notify) every call does nothing.

#include <chrono>
#include <string_view>

namespace suspension::node {

class ServiceManager {
 public:
  using Clock = std::chrono::steady_clock;

  // Reads NOTIFY_SOCKET and WATCHDOG_USEC (and WATCHDOG_PID) once.
  ServiceManager();

  bool notifying() const { return notifying_; }
  // Zero: no watchdog asked for.
  std::chrono::microseconds watchdog_interval() const { return watchdog_; }

  // The service is up; `status` is shown by `systemctl status`.
  void ready(std::string_view status);
  // The loop went round once (with the node's lock taken, so a deadlock
  // stops it): the watchdog is fed at half its interval.
  void progress(Clock::time_point now = Clock::now());
  void stopping();

 private:
  void notify(std::string_view message);

  bool notifying_ = false;
  bool stopping_ = false;
  std::chrono::microseconds watchdog_{0};
  Clock::time_point last_feed_{};
};

}  // namespace suspension::node
