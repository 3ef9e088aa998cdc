// A tune across MPI ranks (docs/tuning.md, "Threads and ranks"): every rank runs its own share
// of the multi-start's instances (rank r, T threads: starts r·T … r·T + T − 1), and rank 0
// gathers every rank's evaluations and picks the best, as one process with all the starts
// would. The bytes travel through SweepComm::gather (framework/sweep/sweep_comm.hpp).
#pragma once

#include <string>
#include <vector>

#include "framework/tune/optimizer.hpp"

namespace piezosim {

/// A rank's result as bytes (every field; doubles bit for bit).
std::string serialize_result(const OptimizerResult& result);
/// @throws Error on a malformed blob.
OptimizerResult deserialize_result(const std::string& blob);

/// The result of all `parts`, each the result of a disjoint share of the starts, given in the
/// order of their starts (rank order): the history and the instances one part after the other,
/// the evaluations summed, interrupted when any was, and the best point chosen as optimize()
/// chooses among its instances (better_record; on a tie the earlier part's), so that R ranks of
/// T threads give the best point of one process running R·T starts.
OptimizerResult merge_results(const std::vector<OptimizerResult>& parts, bool maximize);

}  // namespace piezosim
