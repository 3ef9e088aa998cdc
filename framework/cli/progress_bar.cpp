// See progress_bar.hpp.
#include "framework/cli/progress_bar.hpp"

#include <cstdio>

namespace piezosim::cli {

ProgressBar::ProgressBar(std::string label, std::chrono::milliseconds delay)
    : label_(std::move(label)), start_(std::chrono::steady_clock::now()), delay_(delay) {}

std::string ProgressBar::cells(int filled) {
  return std::string(static_cast<std::size_t>(filled), '#') +
         std::string(static_cast<std::size_t>(kWidth - filled), ' ');
}

void ProgressBar::draw_fraction(double f) {
  if (std::chrono::steady_clock::now() - start_ < delay_) return;
  const int filled = static_cast<int>(f * kWidth);
  std::fprintf(stderr, "\r  %s[%s] %3.0f%%", label_.c_str(), cells(filled).c_str(), 100 * f);
  drawn_ = true;
  clear_width_ = 50;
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
