#include "node_support/realtime.h"

#include <spdlog/spdlog.h>

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace suspension::node {

bool parse_rt_priority(const std::string& value, int& priority) {
  if (value.empty() || value.size() > 2 || value.find_first_not_of("0123456789") != std::string::npos) return false;
  priority = std::stoi(value);
  return priority <= kMaxRtPriority;
}

RealtimeOutcome enter_realtime(int priority, const std::string& program, bool lock_memory) {
  RealtimeOutcome outcome;
  if (priority <= 0) return outcome;
  sched_param param{};
  param.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &param) == 0) {
    outcome.scheduled = true;
  } else {
    outcome.detail = std::string("SCHED_FIFO ") + std::to_string(priority) + ": " + std::strerror(errno);
  }
  // Lock memory only where the limit cannot bite later: with MCL_FUTURE a
  // capped RLIMIT_MEMLOCK would turn the middleware's next allocation into
  // a failure. Root (CAP_IPC_LOCK) or an unlimited limit, else skip.
  rlimit limit{};
  const bool unlimited = getrlimit(RLIMIT_MEMLOCK, &limit) == 0 && limit.rlim_cur == RLIM_INFINITY;
  if (!lock_memory) {
    outcome.detail += std::string(outcome.detail.empty() ? "" : "; ") + "memory not locked (not asked to)";
  } else if (unlimited || geteuid() == 0) {
    // Every thread made from now on (the middleware's) gets a stack of
    // kThreadStackBytes: with MCL_FUTURE each stack is locked and resident
    // whole, and glibc's default (RLIMIT_STACK, 8 MiB) made 40 of a corner's
    // 62 MB.
    pthread_attr_t attr;
    if (pthread_getattr_default_np(&attr) == 0) {
      if (pthread_attr_setstacksize(&attr, kThreadStackBytes) != 0 || pthread_setattr_default_np(&attr) != 0) {
        outcome.detail += std::string(outcome.detail.empty() ? "" : "; ") + "thread stack size not set";
      }
      pthread_attr_destroy(&attr);
    }
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      outcome.memory_locked = true;
    } else {
      outcome.detail += std::string(outcome.detail.empty() ? "" : "; ") + "mlockall: " + std::strerror(errno);
    }
  } else {
    outcome.detail += std::string(outcome.detail.empty() ? "" : "; ") + "memory not locked (RLIMIT_MEMLOCK is capped)";
  }
  if (outcome.scheduled && outcome.memory_locked) {
    spdlog::info("{}: SCHED_FIFO priority {}, memory locked", program, priority);
  } else {
    spdlog::warn("{}: real-time scheduling incomplete ({}); running on{}", program, outcome.detail,
                 outcome.scheduled ? " under SCHED_FIFO" : " with the normal policy");
  }
  return outcome;
}

}  // namespace suspension::node
