// What a command leaves behind when it is stopped (docs/VERDICTS.md "Verdicts fail closed": no
// half-written output). Paths under construction (temporary files, staged report folders)
// are registered while they exist; SIGINT and SIGTERM remove every one of them and end the
// process with 130 / 143 (128 + the signal, the shell's convention).
//
// Signals are taken by one thread that waits for them (sigwait), not by a handler: the
// removal then runs ordinary code (std::filesystem, locks), which a handler could not
// (POSIX.1-2017 2.4.3 lists the few async-signal-safe functions). For that, the signals
// are blocked in every thread: installInterruptCleanup() must run in main before any other
// thread starts (threads inherit the mask).
#pragma once

#include <mutex>
#include <string>

namespace plumb {

// Blocks SIGINT and SIGTERM in the calling thread and starts the thread that waits for
// them. Call once, first thing in main.
void installInterruptCleanup();

// While registered, `path` (a file or a folder) is removed if the process is interrupted.
void registerPartial(const std::string &path);
void unregisterPartial(const std::string &path);

// While registered, the process group `pgid` (a child started in a group of its own: the
// application under apitrace, Xvfb) is killed (SIGKILL) if the process is interrupted, so
// that no child outlives plumb.
void registerChildGroup(int pgid);
void unregisterChildGroup(int pgid);

// While the returned lock is held, an interrupt waits: the removal runs after it is
// released (a report being moved into place is not cut in half by SIGINT / SIGTERM).
std::unique_lock<std::mutex> deferInterrupts();

// Is `path` (absolute, normalised) inside a registered folder? A report folder being
// staged by an outer command (plumb check runs plumb compare into its own staging folder)
// is written in place.
bool insideRegisteredFolder(const std::string &path);

}  // namespace plumb
