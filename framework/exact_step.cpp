#include "framework/exact_step.hpp"

#include <cmath>

#include "framework/balancing.hpp"
#include "framework/error.hpp"
#include "framework/small_matvec.hpp"

namespace piezosim {

ExactLinearStep::ExactLinearStep(Block& block, const std::vector<InputSource>& sources)
    : block_(block) {
  Eigen::MatrixXd a, b;
  block_.linear_dynamics(&a, &b);
  n_ = static_cast<int>(a.rows());
  const auto& inputs = block_.inputs();
  const auto source = [&](std::size_t p) {
    return p < sources.size() ? sources[p] : InputSource{};
  };
  // Layout of the augmented vector: x, then each generator's z, then the held entries.
  int z_total = 0;
  for (std::size_t p = 0; p < inputs.size(); ++p) {
    const Block* g = source(p).generator;
    if (g == nullptr) continue;
    bool seen = false;
    for (const auto& known : generators_) seen = seen || known.block == g;
    if (seen) continue;
    Eigen::MatrixXd s, h;
    g->linear_generator(&s, &h);
    generators_.push_back(Generator{g, n_ + z_total, static_cast<int>(s.rows())});
    z_total += static_cast<int>(s.rows());
  }
  int held = 0;
  for (std::size_t p = 0; p < inputs.size(); ++p) {
    if (source(p).generator == nullptr) held += inputs[p].width;
  }
  cols_ = n_ + z_total + held;
  augmented_ = Eigen::MatrixXd::Zero(cols_, cols_);
  augmented_.topLeftCorner(n_, n_) = a;
  int column = 0;      // of B
  int held_index = 0;  // among the held entries
  for (std::size_t p = 0; p < inputs.size(); ++p) {
    const int width = inputs[p].width;
    const InputSource src = source(p);
    if (src.generator == nullptr) {
      for (int i = 0; i < width; ++i) {
        augmented_.block(0, n_ + z_total + held_index, n_, 1) = b.col(column + i);
        u_sources_.push_back(inputs[p].data + i);
        ++held_index;
      }
    } else {
      const Generator* gen = nullptr;
      for (const auto& g : generators_) {
        if (g.block == src.generator) gen = &g;
      }
      Eigen::MatrixXd s, h;
      src.generator->linear_generator(&s, &h);
      if (src.first_row + width > h.rows()) {
        throw Error("ExactLinearStep: generator '" + src.generator->name() + "' has " +
                    std::to_string(h.rows()) + " output rows, port needs " +
                    std::to_string(src.first_row + width));
      }
      // u_p = H_p z enters as B_p H_p z; the generator's own block row is S.
      augmented_.block(0, gen->offset, n_, gen->size) +=
          b.middleCols(column, width) * h.middleRows(src.first_row, width);
      augmented_.block(gen->offset, gen->offset, gen->size, gen->size) = s;
    }
    column += width;
  }
  xu_.assign(static_cast<std::size_t>(cols_), 0.0);
  z_.assign(static_cast<std::size_t>(z_total), 0.0);
  if (generators_.empty() && n_ < 16 && held < 16) held_kernel_ = held_kernel_for(n_, held);
}

const ExactLinearStep::Transition& ExactLinearStep::transition(std::int64_t ticks, double seconds) {
  for (std::size_t k = 0; k < cache_.size(); ++k) {
    if (cache_[k].ticks == ticks) {
      last_ = k;
      return cache_[k];
    }
  }
  if (uncached_.ticks == ticks) return uncached_;
  const Eigen::MatrixXd e = balanced_exp(augmented_ * seconds);
  // Rates whose periods share no small multiple, or dense rows at many offsets into an
  // interval, could ask for ever new lengths: past kMaxCached the rows are computed per use
  // instead of kept (slower, still exact, memory bounded).
  Transition& tr = cache_.size() < kMaxCached ? cache_.emplace_back() : uncached_;
  tr.ticks = ticks;
  tr.rows.resize(static_cast<std::size_t>(n_) * static_cast<std::size_t>(cols_));
  for (int j = 0; j < cols_; ++j) {
    for (int i = 0; i < n_; ++i)
      tr.rows[static_cast<std::size_t>(j) * static_cast<std::size_t>(n_) +
              static_cast<std::size_t>(i)] = e(i, j);
  }
  tr.generator_rows.clear();
  for (const auto& g : generators_) {
    for (int j = 0; j < g.size; ++j) {
      for (int i = 0; i < g.size; ++i) {
        tr.generator_rows.push_back(e(g.offset + i, g.offset + j));
      }
    }
  }
  if (&tr == &uncached_) return uncached_;
  last_ = cache_.size() - 1;
  return tr;
}

namespace {

/// [x; u] gathered into registers, then multiply_fixed: no loops, no copy through xu_.
template <int N, int M>
void apply_held(const double* columns, const double* const* u_sources, double* state) {
  double xu[N + M];
  for (int i = 0; i < N; ++i) xu[i] = state[i];
  for (int j = 0; j < M; ++j) xu[N + j] = *u_sources[j];
  small_matvec::multiply_fixed<N, N + M>(columns, xu, state);
}

/// z ← E z0 for a k × k column-major E (a generator's e^{ST}); k = 3 (a sine) unrolled.
void propagate(int k, const double* __restrict e, const double* __restrict z0,
               double* __restrict z) {
  if (k == 3) {
    const double a = z0[0], b = z0[1], c = z0[2];
    z[0] = e[0] * a + e[3] * b + e[6] * c;
    z[1] = e[1] * a + e[4] * b + e[7] * c;
    z[2] = e[2] * a + e[5] * b + e[8] * c;
    return;
  }
  for (int i = 0; i < k; ++i) {
    double sum = 0.0;
    for (int j = 0; j < k; ++j) sum += e[j * k + i] * z0[j];
    z[i] = sum;
  }
}

}  // namespace

ExactLinearStep::HeldKernel ExactLinearStep::held_kernel_for(int n, int held) {
  switch (n * 16 + held) {
    case 1 * 16 + 1:
      return apply_held<1, 1>;
    case 2 * 16 + 1:
      return apply_held<2, 1>;
    case 2 * 16 + 2:
      return apply_held<2, 2>;
    case 3 * 16 + 1:
      return apply_held<3, 1>;
    case 4 * 16 + 1:
      return apply_held<4, 1>;
    case 4 * 16 + 2:
      return apply_held<4, 2>;
    case 4 * 16 + 4:  // plant.xy_stage: ux, uy, wx, wy
      return apply_held<4, 4>;
    default:
      return nullptr;
  }
}

int ExactLinearStep::cached_transition(std::int64_t ticks, const TimeBase& time_base) {
  const Transition& tr = transition(ticks, time_base.seconds(ticks));
  if (&tr == &uncached_) return -1;
  return static_cast<int>(&tr - cache_.data());
}

void ExactLinearStep::apply_general(const Transition& tr, double* state, std::int64_t from_tick,
                                    double t_start) {
  double* xu = xu_.data();
  for (int i = 0; i < n_; ++i) xu[i] = state[i];
  if (!generators_.empty()) {
    const int z_from = generators_.front().offset;
    const int z_size = static_cast<int>(z_.size());
    if (from_tick == z_tick_ && z_intervals_ < kResyncIntervals) {
      for (int i = 0; i < z_size; ++i) xu[z_from + i] = z_[static_cast<std::size_t>(i)];
      ++z_intervals_;
    } else {
      for (const auto& g : generators_) g.block->generator_state(t_start, xu + g.offset);
      z_intervals_ = 0;
    }
  }
  const int held_from = cols_ - static_cast<int>(u_sources_.size());
  for (std::size_t i = 0; i < u_sources_.size(); ++i) {
    xu[held_from + static_cast<int>(i)] = *u_sources_[i];
  }
  small_matvec::multiply(n_, cols_, tr.rows.data(), xu, state);
  if (!generators_.empty()) {
    // z at the end of the interval, for the next one: z ← e^{ST} z per generator.
    const double* e = tr.generator_rows.data();
    double* z = z_.data();
    for (const auto& g : generators_) {
      propagate(g.size, e, xu + g.offset, z);
      e += static_cast<std::ptrdiff_t>(g.size) * g.size;
      z += g.size;
    }
    z_tick_ = from_tick + tr.ticks;
  }
}

}  // namespace piezosim
