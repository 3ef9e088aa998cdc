// Run records: their status names, and their bytes for SweepComm::gather (records.hpp,
// record_bytes.hpp).
#include "framework/sweep/records.hpp"

#include "framework/error.hpp"
#include "framework/sweep/byte_codec.hpp"
#include "framework/sweep/record_bytes.hpp"

namespace piezosim {

const char* status_name(RunStatus s) {
  switch (s) {
    case RunStatus::kCompleted:
      return "completed";
    case RunStatus::kFailed:
      return "failed";
    case RunStatus::kInvalid:
      return "invalid";
    case RunStatus::kInterrupted:
      return "interrupted";
    case RunStatus::kNotRun:
      return "not run";
  }
  return "not run";
}

std::string serialize_records(const std::vector<RunRecord>& records) {
  ByteWriter w;
  w.raw(static_cast<std::uint64_t>(records.size()));
  for (const auto& r : records) {
    w.raw(static_cast<std::uint64_t>(r.index));
    w.raw(static_cast<std::uint8_t>(r.status));
    w.str(r.message);
    w.raw(r.t_reached);
    w.raw(r.wall_time);
    w.raw(r.steps);
    w.raw(static_cast<std::uint8_t>(r.has_file));
    w.raw(static_cast<std::uint64_t>(r.metrics.size()));
    for (const auto& m : r.metrics) {
      w.str(m.block);
      w.str(m.name);
      w.str(m.unit);
      w.raw(m.value);
    }
  }
  return w.out;
}

std::vector<RunRecord> deserialize_records(const std::string& blob) {
  ByteReader r{blob, "sweep: run records"};
  std::vector<RunRecord> out(r.count(1));
  for (auto& rec : out) {
    rec.index = static_cast<std::size_t>(r.raw<std::uint64_t>());
    const auto status = r.raw<std::uint8_t>();
    if (status > static_cast<std::uint8_t>(RunStatus::kNotRun)) throw Error("sweep: bad record");
    rec.status = static_cast<RunStatus>(status);
    rec.message = r.str();
    rec.t_reached = r.raw<double>();
    rec.wall_time = r.raw<double>();
    rec.steps = r.raw<std::int64_t>();
    rec.has_file = r.raw<std::uint8_t>() != 0;
    rec.metrics.resize(r.count(1));
    for (auto& m : rec.metrics) {
      m.block = r.str();
      m.name = r.str();
      m.unit = r.str();
      m.value = r.raw<double>();
    }
  }
  if (r.pos != blob.size()) throw Error("sweep: trailing bytes after the run records");
  return out;
}

}  // namespace piezosim
