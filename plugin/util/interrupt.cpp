#include "util/interrupt.h"

#include <unistd.h>

#include <atomic>
#include <csignal>

namespace accattack {

namespace {
volatile std::sig_atomic_t g_signal = 0;
std::atomic<InterruptForwarder> g_forwarder{nullptr};  // lock-free: usable in the handler
static_assert(std::atomic<InterruptForwarder>::is_always_lock_free);

extern "C" void OnInterrupt(int sig) {
  if (g_signal != 0) ::_exit(128 + sig);  // the second Ctrl-C: at once
  g_signal = sig;
  if (const InterruptForwarder f = g_forwarder.load()) f(sig);
}
}  // namespace

void InstallInterruptHandlers() {
  struct sigaction sa {};
  sa.sa_handler = OnInterrupt;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int PendingSignal() { return static_cast<int>(g_signal); }
void ClearPendingSignal() { g_signal = 0; }
void NotePendingSignal(int signal_number) { g_signal = signal_number; }
InterruptForwarder SetInterruptForwarder(InterruptForwarder forwarder) {
  return g_forwarder.exchange(forwarder);
}

Interrupted::Interrupted(int signal_number, const std::string& detail)
    : std::runtime_error("interrupted by " + SignalName(signal_number) +
                         (detail.empty() ? "" : " (" + detail + ")")),
      signal_(signal_number) {}

std::string SignalName(int signal_number) {
  if (signal_number == SIGINT) return "SIGINT";
  if (signal_number == SIGTERM) return "SIGTERM";
  return "signal " + std::to_string(signal_number);
}

}  // namespace accattack
