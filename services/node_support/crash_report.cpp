#include "node_support/crash_report.h"

#include <execinfo.h>
#include <unistd.h>

#include <csignal>
#include <cstdint>
#include <cstring>

namespace suspension::node {
namespace {

const char* g_program = "?";
constexpr int kSignals[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};

void put(const char* text) {
  const std::size_t n = std::strlen(text);
  // Nothing to be done about a failed write to stderr from a dying process.
  [[maybe_unused]] const auto written = ::write(STDERR_FILENO, text, n);
}

// Formats without the heap or locale: write(2) is what a handler may call.
void put_unsigned(std::uintptr_t value, unsigned base) {
  char digits[2 + 2 * sizeof value + 1];
  char* at = digits + sizeof digits;
  *--at = '\0';
  do {
    *--at = "0123456789abcdef"[value % base];
    value /= base;
  } while (value != 0);
  if (base == 16) {
    *--at = 'x';
    *--at = '0';
  }
  put(at);
}

const char* code_name(int signal, int code) {
  switch (signal) {
    case SIGSEGV:
      if (code == SEGV_MAPERR) return "SEGV_MAPERR (address not mapped)";
      if (code == SEGV_ACCERR) return "SEGV_ACCERR (no permission for the access)";
      break;
    case SIGBUS:
      if (code == BUS_ADRALN) return "BUS_ADRALN (misaligned address)";
      if (code == BUS_ADRERR) return "BUS_ADRERR (nonexistent address: a mapped file truncated or unreadable)";
      if (code == BUS_OBJERR) return "BUS_OBJERR (object-specific hardware error)";
#ifdef BUS_MCEERR_AR
      if (code == BUS_MCEERR_AR) return "BUS_MCEERR_AR (machine-check memory error)";
#endif
      break;
    case SIGFPE:
      if (code == FPE_INTDIV) return "FPE_INTDIV (integer divide by zero)";
      if (code == FPE_INTOVF) return "FPE_INTOVF (integer overflow)";
      break;
    default:
      break;
  }
  if (code == SI_USER) return "SI_USER (sent by kill)";
  if (code == SI_TKILL) return "SI_TKILL (sent by tkill or raise)";
  return nullptr;
}

void on_fatal_signal(int signal, siginfo_t* info, void*) {
  put("\n*** ");
  put(g_program);
  put(" [pid ");
  put_unsigned(static_cast<std::uintptr_t>(::getpid()), 10);
  put("] died of ");
  put(sigabbrev_np(signal) != nullptr ? sigabbrev_np(signal) : "?");
  put(" (signal ");
  put_unsigned(static_cast<std::uintptr_t>(signal), 10);
  put("), si_code ");
  if (const char* name = code_name(signal, info->si_code)) {
    put(name);
  } else {
    put_unsigned(static_cast<std::uintptr_t>(static_cast<unsigned>(info->si_code)), 10);
  }
  if (info->si_code == SI_USER || info->si_code == SI_TKILL) {
    put(", from pid ");
    put_unsigned(static_cast<std::uintptr_t>(info->si_pid), 10);
  } else {
    put(", address ");
    put_unsigned(reinterpret_cast<std::uintptr_t>(info->si_addr), 16);
  }
  put("\nstack (addresses resolve with addr2line -e BINARY -f -C):\n");
  void* frames[64];
  const int depth = ::backtrace(frames, 64);
  ::backtrace_symbols_fd(frames, depth, STDERR_FILENO);
  put("***\n");
  // The default action, so that the exit status and any core are as they
  // would have been: SA_RESETHAND restored it; raise again on return.
  ::raise(signal);
}

}  // namespace

void install_crash_report(const char* program) {
  g_program = program;
  // backtrace() loads libgcc on its first call, which may allocate: do that
  // now, not in a handler.
  void* warm[1];
  ::backtrace(warm, 1);
  static char alternate_stack[64 * 1024];
  stack_t stack{};
  stack.ss_sp = alternate_stack;
  stack.ss_size = sizeof alternate_stack;
  ::sigaltstack(&stack, nullptr);
  struct sigaction action {};
  action.sa_sigaction = on_fatal_signal;
  action.sa_flags = SA_SIGINFO | SA_ONSTACK | SA_RESETHAND;
  sigemptyset(&action.sa_mask);
  for (const int s : kSignals) ::sigaction(s, &action, nullptr);
}

}  // namespace suspension::node
