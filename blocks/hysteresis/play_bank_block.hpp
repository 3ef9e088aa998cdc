// What the two forward Prandtl–Ishlinskii blocks (hysteresis.prandtl_ishlinskii and
// hysteresis.modified_pi) share: a PlayBank (play_operator.hpp) read from the PI family's
// parameters, evaluated in output() against the committed states, advanced in commit(), reset
// at the start of each run. The blocks differ only in their description and in whether `eta`
// is a parameter (the classical operator has every η_i = 1).
#pragma once

#include <utility>

#include "blocks/hysteresis/play_operator.hpp"
#include "framework/block.hpp"

namespace piezosim::blocks {

class PlayBankBlock : public Block {
 public:
  void initialize(double* x0) override {
    (void)x0;
    bank_.reset();
  }
  /// Eq. (2.2)/(2.4) with ERRATA 1–2: y = Σ w_i max{u − r_i, min{u + η_i r_i, z_i}} with the
  /// committed z_i, so a trial evaluation never moves the memory.
  void output(const Context& ctx) const override {
    (void)ctx;
    out(0)[0] = bank_.output(in(0)[0]);
  }
  void commit(const Context& ctx) override {
    (void)ctx;
    bank_.commit(in(0)[0]);
  }

  const hysteresis::PlayBank& bank() const { return bank_; }

 protected:
  PlayBankBlock(const BlockArgs& args, bool has_eta) : Block(args) {
    hysteresis::PiParameters p = hysteresis::read_pi_parameters(*args.params, has_eta);
    bank_ = hysteresis::PlayBank(std::move(p.thresholds), std::move(p.eta), std::move(p.weights),
                                 std::move(p.initial_states));
    set_needs_commit();
  }

 private:
  hysteresis::PlayBank bank_;
};

}  // namespace piezosim::blocks
