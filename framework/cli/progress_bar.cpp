// See progress_bar.hpp.
#include "framework/cli/progress_bar.hpp"

#include <cmath>
#include <cstdio>

namespace piezosim::cli {

ProgressBar::ProgressBar(std::string label, std::chrono::milliseconds delay)
    : label_(std::move(label)), start_(std::chrono::steady_clock::now()), delay_(delay) {}

std::string ProgressBar::cells(int filled) {
  return std::string(static_cast<std::size_t>(filled), '#') +
         std::string(static_cast<std::size_t>(kWidth - filled), ' ');
}

std::string ProgressBar::clock_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "?";
  const auto total = static_cast<long long>(std::llround(seconds));
  char buf[32];
  if (total >= 3600) {
    std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", total / 3600, total / 60 % 60, total % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lld:%02lld", total / 60, total % 60);
  }
  return buf;
}

std::string ProgressBar::run_status(double f, double t_end, double elapsed_s) {
  const double t = f * t_end;
  // Simulated seconds per wall second, and the rest at the speed so far (as tqdm estimates
  // it); neither is known before anything was timed.
  char speed[32] = "?";
  if (elapsed_s > 0.0) std::snprintf(speed, sizeof speed, "%.3g", t / elapsed_s);
  const double left = f > 0.0 ? elapsed_s * (1.0 - f) / f : NAN;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%3.0f%%  t %.4g/%.4g s  %s× real time  %s elapsed  %s left",
                100.0 * f, t, t_end, speed, clock_text(elapsed_s).c_str(),
                clock_text(left).c_str());
  return buf;
}

void ProgressBar::draw_run(double f, double t_end) {
  const auto now = std::chrono::steady_clock::now();
  if (now - start_ < delay_) return;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const std::string status = run_status(f, t_end, elapsed);
  const int filled = static_cast<int>(f * kWidth);
  std::fprintf(stderr, "\r  %s[%s] %s ", label_.c_str(), cells(filled).c_str(), status.c_str());
  std::fflush(stderr);
  drawn_ = true;
  clear_width_ = static_cast<int>(label_.size() + status.size()) + kWidth + 8;
}

void ProgressBar::draw_counts(std::size_t completed, std::size_t failed, std::size_t total,
                              bool force) {
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  const std::size_t finished = completed + failed;
  const int filled =
      total == 0
          ? kWidth
          : static_cast<int>(kWidth * static_cast<double>(finished) / static_cast<double>(total));
  std::fprintf(stderr, "\r  %s[%s] %zu/%zu  done %zu  failed %zu  left %zu ", label_.c_str(),
               cells(filled).c_str(), finished, total, completed, failed, total - finished);
  std::fflush(stderr);
  drawn_ = true;
  clear_width_ = 100;
}

void ProgressBar::clear() {
  if (drawn_) std::fprintf(stderr, "\r%*s\r", clear_width_, "");
}

}  // namespace piezosim::cli
