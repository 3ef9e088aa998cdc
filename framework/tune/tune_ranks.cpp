// A rank's optimiser result as bytes, and the merge of the ranks' results; see tune_ranks.hpp.
#include "framework/tune/tune_ranks.hpp"

#include <cstdint>
#include <limits>

#include "framework/error.hpp"
#include "framework/sweep/byte_codec.hpp"

namespace piezosim {

namespace {

void write_doubles(ByteWriter& w, const std::vector<double>& v) {
  w.raw(static_cast<std::uint64_t>(v.size()));
  for (const double d : v) w.raw(d);
}

std::vector<double> read_doubles(ByteReader& r) {
  std::vector<double> v(r.count(sizeof(double)));
  for (double& d : v) d = r.raw<double>();
  return v;
}

void write_record(ByteWriter& w, const OptimizerRecord& h) {
  w.raw(static_cast<std::int64_t>(h.start));
  write_doubles(w, h.x);
  w.raw(h.objective);
  write_doubles(w, h.constraints);
  w.str(h.status);
  w.raw(static_cast<std::uint8_t>(h.feasible));
  w.raw(h.wall_time);
  w.raw(h.elapsed);
}

/// An int that was written from an int (a start index, a count).
int read_int(ByteReader& r) {
  const auto v = r.raw<std::int64_t>();
  if (v < 0 || v > std::numeric_limits<int>::max())
    throw Error("tune: a rank's result holds a bad count");
  return static_cast<int>(v);
}

OptimizerRecord read_record(ByteReader& r) {
  OptimizerRecord h;
  h.start = read_int(r);
  h.x = read_doubles(r);
  h.objective = r.raw<double>();
  h.constraints = read_doubles(r);
  h.status = r.str();
  h.feasible = r.raw<std::uint8_t>() != 0;
  h.wall_time = r.raw<double>();
  h.elapsed = r.raw<double>();
  return h;
}

/// The smallest size a record takes (for the reader's count check).
constexpr std::size_t kRecordBytes = 8 + 8 + 8 + 8 + 8 + 1 + 8 + 8;

}  // namespace

std::string serialize_result(const OptimizerResult& res) {
  ByteWriter w;
  write_doubles(w, res.best_x);
  w.raw(res.best_objective);
  write_doubles(w, res.best_constraints);
  w.raw(static_cast<std::uint8_t>(res.found));
  w.raw(static_cast<std::uint8_t>(res.feasible));
  w.raw(static_cast<std::int64_t>(res.evaluations));
  w.raw(static_cast<std::uint8_t>(res.interrupted));
  w.str(res.return_code);
  w.raw(static_cast<std::uint64_t>(res.starts.size()));
  for (const StartOutcome& s : res.starts) {
    w.raw(static_cast<std::int64_t>(s.start));
    w.str(s.algorithm);
    w.str(s.return_code);
    w.raw(static_cast<std::int64_t>(s.evaluations));
  }
  w.raw(static_cast<std::uint64_t>(res.history.size()));
  for (const OptimizerRecord& h : res.history) write_record(w, h);
  return w.out;
}

OptimizerResult deserialize_result(const std::string& blob) {
  ByteReader r{blob, "tune: a rank's result"};
  OptimizerResult res;
  res.best_x = read_doubles(r);
  res.best_objective = r.raw<double>();
  res.best_constraints = read_doubles(r);
  res.found = r.raw<std::uint8_t>() != 0;
  res.feasible = r.raw<std::uint8_t>() != 0;
  res.evaluations = read_int(r);
  res.interrupted = r.raw<std::uint8_t>() != 0;
  res.return_code = r.str();
  res.starts.resize(r.count(8 + 8 + 8 + 8));
  for (StartOutcome& s : res.starts) {
    s.start = read_int(r);
    s.algorithm = r.str();
    s.return_code = r.str();
    s.evaluations = read_int(r);
  }
  res.history.resize(r.count(kRecordBytes));
  for (OptimizerRecord& h : res.history) h = read_record(r);
  if (!r.done()) throw Error("tune: trailing bytes after a rank's result");
  return res;
}

OptimizerResult merge_results(const std::vector<OptimizerResult>& parts, bool maximize) {
  OptimizerResult out;
  const OptimizerResult* winner = nullptr;
  OptimizerRecord best;
  for (const OptimizerResult& p : parts) {
    out.evaluations += p.evaluations;
    out.interrupted = out.interrupted || p.interrupted;
    out.starts.insert(out.starts.end(), p.starts.begin(), p.starts.end());
    out.history.insert(out.history.end(), p.history.begin(), p.history.end());
    if (p.best_x.empty()) continue;  // this share evaluated nothing
    OptimizerRecord candidate;
    candidate.x = p.best_x;
    candidate.objective = p.best_objective;
    candidate.constraints = p.best_constraints;
    candidate.feasible = p.feasible;
    if (winner == nullptr || better_record(candidate, best, maximize)) {
      winner = &p;
      best = std::move(candidate);
    }
  }
  if (winner != nullptr) {
    out.best_x = winner->best_x;
    out.best_objective = winner->best_objective;
    out.best_constraints = winner->best_constraints;
    out.found = winner->found;
    out.feasible = winner->feasible;
    out.return_code = winner->return_code;
  }
  return out;
}

}  // namespace piezosim
