#include "node_support/service_manager.h"

#include <spdlog/spdlog.h>
#include <systemd/sd-daemon.h>

#include <cstdint>
#include <cstdlib>
#include <string>

namespace suspension::node {

ServiceManager::ServiceManager() {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  notifying_ = socket != nullptr && socket[0] != '\0';
  if (!notifying_) return;
  std::uint64_t usec = 0;
  // > 0: a watchdog for this process (WATCHDOG_PID, if set, is ours).
  if (sd_watchdog_enabled(0, &usec) > 0 && usec > 0) watchdog_ = std::chrono::microseconds(usec);
}

void ServiceManager::notify(std::string_view message) {
  if (!notifying_) return;
  const std::string text(message);
  const int result = sd_notify(0, text.c_str());
  if (result < 0) spdlog::debug("sd_notify '{}' failed: {}", text, result);
}

void ServiceManager::ready(std::string_view status) {
  notify("READY=1\nSTATUS=" + std::string(status));
  if (watchdog_.count() > 0) {
    spdlog::info("service manager: ready; watchdog of {} ms, fed at half of it", watchdog_.count() / 1000);
    progress();
  }
}

void ServiceManager::progress(Clock::time_point now) {
  if (watchdog_.count() == 0 || stopping_) return;
  if (last_feed_ != Clock::time_point{} && now - last_feed_ < watchdog_ / 2) return;
  last_feed_ = now;
  notify("WATCHDOG=1");
}

void ServiceManager::stopping() {
  if (stopping_) return;
  stopping_ = true;
  notify("STOPPING=1");
}

}  // namespace suspension::node
