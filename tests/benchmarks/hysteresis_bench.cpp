// Benchmark (not a test): the cost of one evaluation — output() then commit(), as the engine
// calls them at every major time — of the hysteresis blocks, on the same 10^6-sample random
// walk, scaled to each block's input range:
//   * hysteresis.modified_pi, the 26 operators of Table 2.1, over 0–60 V;
//   * hysteresis.memory_exponential (the paper's a, τ), closed allocation, 5 and 50 memory
//     units, over 0–100 V;
//   * hysteresis.preisach, a 50×50 weight grid (thresholds 0.6…60 V), over 0–60 V.
// The walk takes uniform steps of up to ±3 % of the range and is clipped to it, so it reverses
// about every other sample (the memory models' worst case: a reversal, a record or a refusal,
// and wipe cascades, at almost every step). A second, smooth walk (the step itself a bounded
// random walk, as a sampled trajectory is) reverses about every 40 samples; it is reported in
// a second table. Blocks are built by the registry and wired by hand (no engine, no copies).
// One line per model and input:
//   <model>  ns/eval=<median>  min=<min>  checksum=<Σ y>
//
//   hysteresis_bench [repetitions=7] [samples=1000000]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "framework/block_factory.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Model {
  std::string label;
  std::string type;
  piezosim::Parameters params;
  double lo, hi;  // input range the walk is scaled to
};

/// A block with one scalar input and one scalar output, wired to two doubles.
class Wired {
 public:
  explicit Wired(Model& m) : block_(piezosim::make_block(m.type, "dut", m.params)) {
    auto& ins = block_->mutable_inputs();
    auto& outs = block_->mutable_outputs();
    ins[0].width = 1;
    ins[0].data = &in_;
    outs[0].data = &out_;
    block_->finalize_widths();
  }
  /// Runs the whole input once from the initial state; returns ns per evaluation and Σ y.
  std::pair<double, double> run(const std::vector<double>& u) {
    block_->initialize(nullptr);
    piezosim::Context ctx{0.0, nullptr, true};
    double sum = 0.0;
    const auto t0 = Clock::now();
    for (const double v : u) {
      in_ = v;
      block_->output(ctx);
      sum += out_;
      block_->commit(ctx);
      ctx.t += 1.0;
    }
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    return {1e9 * s / static_cast<double>(u.size()), sum};
  }

 private:
  std::unique_ptr<piezosim::Block> block_;
  double in_ = 0.0, out_ = 0.0;
};

std::vector<double> random_walk(std::size_t n) {
  std::mt19937_64 rng(20080515);
  std::uniform_real_distribution<double> step(-0.03, 0.03);
  std::vector<double> s(n);
  double x = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    s[k] = x;
    x = std::clamp(x + step(rng), 0.0, 1.0);
  }
  return s;
}

/// The step is itself a random walk (±0.1 % per sample, bounded to ±1 % of the range); the
/// walk reflects at the range ends.
std::vector<double> smooth_walk(std::size_t n) {
  std::mt19937_64 rng(20080516);
  std::uniform_real_distribution<double> kick(-0.001, 0.001);
  std::vector<double> s(n);
  double x = 0.0, d = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    s[k] = x;
    d = std::clamp(d + kick(rng), -0.01, 0.01);
    x += d;
    if (x < 0.0 || x > 1.0) {
      x = std::clamp(x, 0.0, 1.0);
      d = -d;
    }
  }
  return s;
}

std::size_t reversals(const std::vector<double>& w) {
  std::size_t n = 0;
  for (std::size_t k = 2; k < w.size(); ++k) {
    if ((w[k] - w[k - 1]) * (w[k - 1] - w[k - 2]) < 0.0) ++n;
  }
  return n;
}

std::vector<Model> models() {
  std::vector<Model> out;
  {
    Model m{"modified_pi (26 operators, Table 2.1)", "hysteresis.modified_pi", {}, 0.0, 60.0};
    m.params.set("thresholds",
                 std::vector<double>{0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  10, 12, 14,
                                     16, 18, 20, 22, 24, 26, 28, 30, 35, 40, 45, 50, 55});
    m.params.set(
        "weights",
        std::vector<double>{0.0824, 0.0178, 0.0071, 0.0048, 0.0041, 0.0025, 0.0012, 0.0022, 0.0010,
                            0.0007, 0.0011, 0.0003, 0.0033, 0.0018, 0.0011, 0.0009, 0.0031, 0.0023,
                            0.0038, 0.0012, 0.0043, 0.0101, 0.0009, 0.0006, 0.0004, 0.0079});
    m.params.set("eta", std::vector<double>{0.35, 1.04, 1.74, 1.87, 3.13, 0.97, 2.27, 0.69, 0.75,
                                            0.51, 0.54, 0.31, 0.49, 0.26, 0.18, 0.19, 0.17, 0.15,
                                            0.15, 0.07, 0.29, 0.16, 0.35, 0.35, 0.35, 0.35});
    out.push_back(std::move(m));
  }
  for (const std::int64_t units : {5, 50}) {
    Model m{"memory_exponential (" + std::to_string(units) + " units, closed)",
            "hysteresis.memory_exponential",
            {},
            0.0,
            100.0};
    m.params.set("a_ascending", 0.37);
    m.params.set("tau_ascending", -0.019);
    m.params.set("a_descending", 0.58);
    m.params.set("tau_descending", 0.0074);
    m.params.set("range", std::vector<double>{0.0, 100.0});
    m.params.set("output_range", std::vector<double>{0.0, 14.0});
    m.params.set("memory_units", units);
    m.params.set("allocation", std::string("closed"));
    out.push_back(std::move(m));
  }
  {
    constexpr int n = 50;
    Model m{"preisach (50x50 grid)", "hysteresis.preisach", {}, 0.0, 60.0};
    std::vector<double> thresholds(n);
    for (int i = 0; i < n; ++i) thresholds[static_cast<std::size_t>(i)] = 1.2 * (i + 0.5);
    Eigen::MatrixXd w = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j <= i; ++j)
        w(i, j) = 0.01 / (1.0 + 0.2 * (i - j));  // weights fall off the diagonal
    }
    m.params.set("thresholds", thresholds);
    m.params.set("weights", w);
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 7;
  const std::size_t samples =
      argc > 2 ? static_cast<std::size_t>(std::max(1000L, std::atol(argv[2]))) : 1000000;
  std::vector<Model> all = models();
  for (const bool smooth : {false, true}) {
    const std::vector<double> walk = smooth ? smooth_walk(samples) : random_walk(samples);
    std::printf("hysteresis_bench: %s walk, %zu samples (%zu reversals), %d repetitions, medians\n",
                smooth ? "smooth" : "random", samples, reversals(walk), reps);
    for (Model& m : all) {
      Wired block(m);
      std::vector<double> u(walk.size());
      for (std::size_t k = 0; k < u.size(); ++k) u[k] = m.lo + (m.hi - m.lo) * walk[k];
      block.run(u);  // warm-up
      std::vector<double> ns;
      double checksum = 0.0;
      for (int r = 0; r < reps; ++r) {
        const auto [t, sum] = block.run(u);
        ns.push_back(t);
        checksum = sum;
      }
      std::sort(ns.begin(), ns.end());
      std::printf("  %-40s ns/eval=%7.1f  min=%7.1f  checksum=%.9g\n", m.label.c_str(),
                  ns[ns.size() / 2], ns.front(), checksum);
    }
  }
  return 0;
}
