// `piezosim tune`'s evaluations per second on the W1 loop (framework/tune/tuning.hpp), 1 and 2
// threads, beside the sweep's runs per second of the same loop (framework/sweep/): the optimiser
// layer's cost per evaluation. Part of piezosim-bench.
#pragma once

/// Prints one line:
///   TUNE evals_per_s_1thread=… evals_per_s_2threads=… sweep_runs_per_s_1thread=…
///        sweep_runs_per_s_2threads=… ratio_1thread=<tune/sweep> ratio_2threads=<tune/sweep>
void run_tune_bench(int reps);
