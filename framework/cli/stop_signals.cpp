#include "framework/cli/stop_signals.hpp"

#include <csignal>

#include "framework/cli/exit_codes.hpp"

namespace piezosim::cli {

namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};  ///< the signal that raised g_stop

// Async-signal-safe: lock-free atomic stores only.
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);
extern "C" void on_stop_signal(int signal) {
  g_signal.store(signal);
  g_stop.store(true);
}

}  // namespace

const std::atomic<bool>* catch_stop_signals() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  return &g_stop;
}

bool stopped_by_sigterm() { return g_signal.load() == SIGTERM; }

int stopped_exit_status() { return stopped_by_sigterm() ? kExitTerminated : kExitInterrupted; }

}  // namespace piezosim::cli
