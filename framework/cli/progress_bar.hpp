// The command line's progress bar on stderr, fed by the library's progress callbacks
// (Simulator::set_progress_callback for `run`, SweepOptions::progress for `sweep`).
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

namespace piezosim::cli {

class ProgressBar {
 public:
  /// `label` goes before the bar ("rank 0 of 4 "); `delay`: nothing is drawn before it passed
  /// (a short run shows no bar).
  explicit ProgressBar(std::string label = {},
                       std::chrono::milliseconds delay = std::chrono::milliseconds(0));
  /// "[####      ]  40%": the fraction `f` in [0, 1] done.
  void draw_fraction(double f);
  /// "[####      ] 4/10  done 3  failed 1  left 6", at most every 200 ms unless `force`.
  void draw_counts(std::size_t completed, std::size_t failed, std::size_t total,
                   bool force = false);
  /// Blanks the line, when anything was drawn.
  void clear();

 private:
  /// The bar of `filled` of kWidth cells.
  static std::string cells(int filled);
  static constexpr int kWidth = 30;

  std::string label_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::milliseconds delay_;
  std::chrono::steady_clock::time_point last_{};
  bool drawn_ = false;
  int clear_width_ = 50;
};

}  // namespace piezosim::cli
