// W2 of bench/peers (RESULTS.md): the W1 loop swept over kp = linspace(1e5, 3e5, 1000) through
// the sweep machinery (framework/sweep/sweep.hpp), on 1 and 2 threads, next to a hand-written loop of
// the same 1000 copies. Part of piezosim-bench.
#pragma once

#include "benchmarks/core_pinning.hpp"

/// Runs W2 `reps` times on the pinned core (the 2-thread runs unpinned) (medians are printed) and
/// prints one line:
///   W2 time_ms=<engine ms per run> ratio_same=<engine / hand per run> ratio_exact=<same>
///      speedup_2threads=<1-thread time / 2-thread time>  (totals, setup per run)
/// and a warning when the first or last RMS(e) is not the reference value.
void run_w2(int reps, const piezosim::bench::CorePinning& pinning);
