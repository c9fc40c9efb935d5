#pragma once

#include <stdexcept>
#include <string>

namespace accattack {

// SIGINT/SIGTERM: the first one asks the running command to stop at the end of the current
// step (it flushes what it has and writes summary.json with "complete": false); a second one
// ends the process at once. SUMO installs handlers of its own when it starts, so an engine
// calls InstallInterruptHandlers() again after starting it.
void InstallInterruptHandlers();
// The signal received (SIGINT, SIGTERM) or 0.
int PendingSignal();
// For tests and for the sweep's workers: forget a pending signal.
void ClearPendingSignal();
// Called by the handler at the first signal, after it noted it, e.g. to let the Python
// interpreter raise KeyboardInterrupt in the Python code that runs (async-signal-safe code
// only). Returns the previous one; nullptr: none.
using InterruptForwarder = void (*)(int signal_number);
InterruptForwarder SetInterruptForwarder(InterruptForwarder forwarder);
// A SIGINT/SIGTERM that another handler caught (the Python interpreter's, while a callable of
// an attack ran): the running command stops as if this one had.
void NotePendingSignal(int signal_number);

// Thrown where a run notices a pending signal. Exit code 128 + signal (130, 143).
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal_number, const std::string& detail = "");
  int signal_number() const { return signal_; }
  int exit_code() const { return 128 + signal_; }

 private:
  int signal_;
};

// "SIGINT", "SIGTERM", or "signal N".
std::string SignalName(int signal_number);

}  // namespace accattack
