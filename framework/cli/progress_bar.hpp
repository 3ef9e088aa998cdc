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
  /// "[####      ]  40%  t 0.400/1 s  12× real time  0:03 elapsed  0:05 left": the fraction
  /// `f` in [0, 1] of a run of `t_end` simulated seconds done, as tqdm shows a loop.
  void draw_run(double f, double t_end);
  /// The text draw_run draws after `elapsed_s` wall seconds (no bar cells, no carriage return).
  static std::string run_status(double f, double t_end, double elapsed_s);
  /// "1:05", "12:00:07": a wall-clock duration; "?" when it is not finite.
  static std::string clock_text(double seconds);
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
