#pragma once
// What a process says when it dies of a fatal signal (SIGSEGV, SIGBUS,
// SIGFPE, SIGILL, SIGABRT): one block on stderr, written with
// async-signal-safe calls only, naming the program, the signal, its si_code
// (BUS_ADRERR, a file-backed page that could not be read, is not BUS_OBJERR,
// a hardware error), the faulting address and the stack, then the signal's
// default action (a core where the system keeps one, and the same exit
// status as without the report). A CI run once lost a simulator to SIGBUS
// with nothing but its exit status 135 to go by.

namespace suspension::node {

// Installs the handlers, with an alternate stack for the calling thread (a
// stack overflow of the main thread is reported too). `program` must outlive
// the process (a string literal).
void install_crash_report(const char* program);

}  // namespace suspension::node
