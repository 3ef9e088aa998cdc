// Single-thread ratios are measured on one core: both sides of a ratio (piezosim and the
// hand-written loop) run pinned to the same core, because the two cores of a shared machine
// are not equal (one measured 0.72 s against 0.47 s on the same W2 run) and an unpinned
// process lands on either. Multi-thread figures run unpinned, on every core the process may use.
#pragma once

#include <sched.h>

#include <cstdio>
#include <cstdlib>

namespace piezosim::bench {

/// Pins the calling thread (and the threads it starts afterwards) to one core and undoes it.
class CorePinning {
 public:
  /// `core` < 0: the core the process runs on now (or PZ_BENCH_CORE from the environment).
  explicit CorePinning(int core = -1) {
    if (sched_getaffinity(0, sizeof(all_), &all_) != 0) CPU_ZERO(&all_);
    if (core < 0) {
      const char* env = std::getenv("PZ_BENCH_CORE");
      core = env != nullptr ? std::atoi(env) : sched_getcpu();
    }
    core_ = core < 0 ? 0 : core;
    pin();
  }
  int core() const { return core_; }
  /// The single-thread ratios: this process on `core()` only.
  void pin() const {
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(core_, &one);
    if (sched_setaffinity(0, sizeof(one), &one) != 0) {
      std::fprintf(stderr, "bench: warning: could not pin to core %d; ratios are unpinned\n",
                   core_);
    }
  }
  /// The multi-thread figures: every core the process was started with.
  void unpin() const {
    if (CPU_COUNT(&all_) > 0) sched_setaffinity(0, sizeof(all_), &all_);
  }
  int cores_available() const { return CPU_COUNT(&all_); }

 private:
  cpu_set_t all_;
  int core_ = 0;
};

}  // namespace piezosim::bench
