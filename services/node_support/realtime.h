#pragma once
// Real-time scheduling for a process of the 1 kHz loop.
//
// `--rt-priority N` (1..99) puts the whole process under SCHED_FIFO at
// priority N and locks its memory, so a sample is not kept waiting behind
// ordinary work or a page fault. Call it before the DDS participant exists:
// the middleware's threads (receive, events) inherit the policy of the
// thread that creates them.
//
// Priorities, measured on the 2-core machine (tools/bench/distributed-loop,
// 20 s runs, share of commands within the 1 ms period): normal policy
// 95.8 %; everything at 40, 98.3-98.9 %; corners and simulator at 40 with
// the supervisor below (SCHED_OTHER, or FIFO 30), 99.7-99.8 %; but the
// simulator above the corners (30 > 25 > supervisor 20) 83 %, and the
// corners below the supervisor 54 %. The sample -> command chain runs
// through the simulator and the corners, so they share one priority; the
// supervisor is off that chain (its demands apply from the next sample at
// 100 Hz) and goes below, not above.
//
// Without the right (no CAP_SYS_NICE / RLIMIT_RTPRIO) the process runs on
// with the normal policy and says so: real-time scheduling is an
// improvement, never a reason not to start.

#include <cstddef>
#include <string>

namespace suspension::node {

struct RealtimeOutcome {
  bool scheduled = false;      // SCHED_FIFO at the priority asked for
  bool memory_locked = false;  // mlockall(current and future)
  std::string detail;          // what failed and why, for the log
};

inline constexpr int kMaxRtPriority = 99;
// The stack of every thread started after enter_realtime locked memory.
// In a real-time run (plain profile) the deepest thread of a corner, the
// supervisor and the simulator touched 20 kB of its 8 MiB default stack
// (smaps, docs/benchmarks.md); 1 MiB leaves room for deeper paths (the
// secured profile's handshakes were not measured).
inline constexpr std::size_t kThreadStackBytes = std::size_t{1} << 20;

// Parses a --rt-priority value: 0 (off) or 1..99; nothing when malformed.
bool parse_rt_priority(const std::string& value, int& priority);

// Priority 0 does nothing. Logs what it did (info) or could not (warn).
// `lock_memory` false leaves the memory as it is (a test in a process it
// must not pin).
RealtimeOutcome enter_realtime(int priority, const std::string& program, bool lock_memory = true);

}  // namespace suspension::node
