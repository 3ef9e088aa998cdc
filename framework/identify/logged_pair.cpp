#include "framework/identify/logged_pair.hpp"

namespace piezosim::identify {

std::size_t samples_in_window(const LoggedPair& pair, double from, double to) {
  if (pair.t.empty()) return pair.u.size();
  std::size_t n = 0;
  for (const double t : pair.t) n += (t >= from && t <= to) ? 1 : 0;
  return n;
}

}  // namespace piezosim::identify
