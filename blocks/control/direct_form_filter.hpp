// A scalar discrete filter in direct form II transposed, and the block around it, the one
// realisation shared by control.discrete_transfer_function and control.notch.
#pragma once

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include "framework/block.hpp"

namespace piezosim::blocks {

/// H(z) = (b_0 + b_1 z⁻¹ + … + b_n z⁻ⁿ)/(1 + a_1 z⁻¹ + … + a_n z⁻ⁿ), both padded to order n.
/// With the state s (n entries, zero at rest):
///   y_k = b_0·u_k + s_0
///   s_i ← s_{i+1} + b_{i+1}·u_k − a_{i+1}·y_k   (i = 0 … n−1, s_n = 0)
/// output() is the first line (the state unchanged), advance() the second.
class DirectFormFilter {
 public:
  DirectFormFilter() = default;
  /// `b` and `a` as above with a_0 = 1 (the caller normalises); padded with zeros to one order.
  DirectFormFilter(std::vector<double> b, std::vector<double> a)
      : b_(std::move(b)), a_(std::move(a)) {
    const std::size_t size = std::max({b_.size(), a_.size(), std::size_t{1}});
    b_.resize(size, 0.0);
    a_.resize(size, 0.0);
    s_.assign(size - 1, 0.0);
  }

  void reset() { std::fill(s_.begin(), s_.end(), 0.0); }
  double output(double u) const { return b_[0] * u + (s_.empty() ? 0.0 : s_[0]); }
  void advance(double u) {
    const double y = output(u);
    const std::size_t n = s_.size();
    for (std::size_t i = 0; i < n; ++i) {
      const double next = i + 1 < n ? s_[i + 1] : 0.0;
      s_[i] = next + b_[i + 1] * u - a_[i + 1] * y;
    }
  }
  const std::vector<double>& numerator() const { return b_; }
  const std::vector<double>& denominator() const { return a_; }

 private:
  std::vector<double> b_{0.0};
  std::vector<double> a_{1.0};
  std::vector<double> s_;
};

/// A discrete block whose input `u` passes through `filter_` at its hits, its output `y` held
/// in between and 0 before the first hit. A derived block sets `filter_` and its sample time in
/// its constructor.
class DirectFormFilterBlock : public Block {
 public:
  using Block::Block;

  void initialize(double* x0) override {
    (void)x0;
    filter_.reset();
    if (double* y = out(0)) y[0] = 0.0;  // held before the first hit
  }
  void output(const Context& ctx) const override {
    (void)ctx;
    out(0)[0] = filter_.output(in(0)[0]);
  }
  void update(const Context& ctx) override {
    (void)ctx;
    filter_.advance(in(0)[0]);
  }

 protected:
  DirectFormFilter filter_;
};

}  // namespace piezosim::blocks
