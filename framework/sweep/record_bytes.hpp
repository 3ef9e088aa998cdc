// Internal to framework/sweep/ (and its tests): run records as bytes, passed between MPI ranks
// through SweepComm::gather.
#pragma once

#include <string>
#include <vector>

#include "framework/sweep/records.hpp"

namespace piezosim {

/// The records of some runs as bytes (doubles bit for bit), for SweepComm::gather.
std::string serialize_records(const std::vector<RunRecord>& records);
/// @throws Error on a malformed blob.
std::vector<RunRecord> deserialize_records(const std::string& blob);

}  // namespace piezosim
