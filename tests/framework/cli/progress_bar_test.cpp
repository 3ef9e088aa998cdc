// The run's progress line: what a user waits for, as tqdm shows it.
#include <doctest/doctest.h>

#include <cmath>

#include "framework/cli/progress_bar.hpp"

using piezosim::cli::ProgressBar;

TEST_CASE("progress bar: clock text of a wall-clock duration") {
  CHECK(ProgressBar::clock_text(0.0) == "0:00");
  CHECK(ProgressBar::clock_text(65.4) == "1:05");
  CHECK(ProgressBar::clock_text(43207.0) == "12:00:07");
  CHECK(ProgressBar::clock_text(NAN) == "?");
  CHECK(ProgressBar::clock_text(-1.0) == "?");
}

TEST_CASE("progress bar: a run's status says simulated time, speed, elapsed and left") {
  // 40 % of a 2 s run after 8 wall seconds: t = 0.8 s, 0.1× real time, 12 s to go.
  CHECK(ProgressBar::run_status(0.4, 2.0, 8.0) ==
        " 40%  t 0.8/2 s  0.1× real time  0:08 elapsed  0:12 left");
  // Faster than real time.
  CHECK(ProgressBar::run_status(0.5, 100.0, 2.0) ==
        " 50%  t 50/100 s  25× real time  0:02 elapsed  0:02 left");
  // Nothing timed yet: speed and the rest are not known.
  CHECK(ProgressBar::run_status(0.0, 1.0, 0.0) ==
        "  0%  t 0/1 s  ?× real time  0:00 elapsed  ? left");
}
