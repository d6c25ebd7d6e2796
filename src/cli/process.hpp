#pragma once
// The process around a command: signals and standard output (the robustness issue).
//
// Signals. SIGINT, SIGTERM and SIGHUP are handled alike from the first instruction of main:
//  - while a run computes ("graceful"), the first one sets stop_flag(): no new case starts, the
//    cases in flight get a second to finish, the completed ones are written (complete = false)
//    and the run exits 130;
//  - otherwise (planning, the other commands), and for a second signal during a run, the process
//    ends at once: the temporaries being written are removed, a line on stderr, exit 130.
// SIGXFSZ is ignored: a write beyond `ulimit -f` fails with EFBIG (an I/O error, exit 3) instead
// of killing the process. SIGPIPE keeps its default: `ccflutter summary x.h5 | head` ends quietly
// like any Unix filter when the reader goes away.
//
// Standard output goes through a buffer of our own that remembers the first failed write, so
// that a full disk or /dev/full is exit 3 with the reason, never exit 0 with truncated output.

#include <atomic>
#include <string>

namespace ccflutter::cli {

void install_signal_handlers();
/// While graceful, the first signal only requests a stop (see above).
void set_graceful(bool graceful);
/// What the line printed when a signal ends the process says after "interrupted by SIGxxx"
/// (a string literal or another string that lives to the end of the process).
void set_interrupt_note(const char* note);
const std::atomic<bool>& stop_flag();
/// "SIGINT", "SIGTERM", "SIGHUP"; "" before any signal.
const char* received_signal_name();

/// Route std::cout through the checked buffer (at the start of main).
void check_standard_output();
/// Flush standard output; "" if everything written reached it, else the reason.
std::string standard_output_problem();

}  // namespace ccflutter::cli
