// What the host itself gives a 1 kHz loop: one thread, nothing else to do,
// sleeping to absolute 1 ms instants (as the simulator's clock does) and
// measuring how late each wake-up is. This is the floor under the
// distributed loop's "commands within the sample period": a period in which
// the host wakes a sleeping thread more than a period late cannot be met by
// any process on it.
//   timer_jitter [SECONDS (10)] [SCHED_FIFO PRIORITY (0: normal policy)]
// Prints p50 / p99 / p99.9 / max lateness and the share later than one period.

#include <sched.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  const int seconds = argc > 1 ? std::atoi(argv[1]) : 10;
  const int priority = argc > 2 ? std::atoi(argv[2]) : 0;
  constexpr long kPeriodNs = 1'000'000;
  if (seconds <= 0 || priority < 0 || priority > 99) {
    std::fprintf(stderr, "usage: timer_jitter [SECONDS] [PRIORITY 0..99]\n");
    return 2;
  }
  if (priority > 0) {
    sched_param param{};
    param.sched_priority = priority;
    if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
      std::fprintf(stderr, "timer_jitter: SCHED_FIFO %d: %s\n", priority, std::strerror(errno));
      return 1;
    }
  }
  const std::size_t n = static_cast<std::size_t>(seconds) * 1000;
  std::vector<long> lateness_ns;
  lateness_ns.reserve(n);
  timespec due{};
  clock_gettime(CLOCK_MONOTONIC, &due);
  for (std::size_t i = 0; i < n; ++i) {
    due.tv_nsec += kPeriodNs;
    if (due.tv_nsec >= 1'000'000'000) {
      due.tv_nsec -= 1'000'000'000;
      ++due.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &due, nullptr);
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    lateness_ns.push_back((now.tv_sec - due.tv_sec) * 1'000'000'000L + (now.tv_nsec - due.tv_nsec));
  }
  const auto late = static_cast<std::size_t>(
      std::count_if(lateness_ns.begin(), lateness_ns.end(), [](long x) { return x > kPeriodNs; }));
  std::sort(lateness_ns.begin(), lateness_ns.end());
  auto at = [&](double q) {
    return static_cast<double>(lateness_ns[static_cast<std::size_t>(q * static_cast<double>(n - 1))]) / 1e3;
  };
  std::printf(
      "timer wake-ups at 1 kHz, %d s, %s: lateness p50 %.0f us, p99 %.0f us, p99.9 %.0f us, max %.0f us; "
      "later than one period: %zu of %zu (%.2f %%)\n",
      seconds, priority > 0 ? ("SCHED_FIFO " + std::to_string(priority)).c_str() : "normal policy", at(0.5), at(0.99),
      at(0.999), at(1.0), late, n, 100.0 * static_cast<double>(late) / static_cast<double>(n));
  return 0;
}
