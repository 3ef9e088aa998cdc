// The AFM workload of issue 13: scenarios/ch3_afm_raster.toml as written — 30 Hz, 256 lines,
// 8.53 s simulated at 20 kHz, two complete imaging chains (stage, controllers, cantilever,
// image) — through the whole engine with its HDF5 file. Part of piezosim-bench.
#pragma once

/// Runs the workload `reps` times (medians are printed) and prints one line:
///   AFM time_s=<wall s per run> per_simulated_s_ms=<ms per simulated s>
///       per_sample_ns=<ns per 20 kHz sample> w1_per_sample_ns=<the same of W1>
/// `w1_seconds_per_sample` is W1's median simulate time divided by its samples.
void run_afm(int reps, double w1_seconds_per_sample);
