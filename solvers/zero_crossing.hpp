// The zero-crossing rule shared by the integrators that detect crossings themselves (rk4, and the
// ARKODE drivers when they bridge a rounding-size interval without ARKODE).
#pragma once

namespace piezosim {

/// +1 (rising) or -1 (falling) when g went from `before` to `after` across zero in a direction
/// that `direction` (+1, -1, 0 = both) enables; 0 otherwise. Reaching exactly zero counts as a
/// crossing; starting from exactly zero does not (the function has just fired, or starts on its
/// root, and waits until it leaves zero) — the convention of ARKODE's root finder.
inline int zero_crossing(int direction, double before, double after) {
  if (before == 0.0 || direction * before > 0.0) return 0;
  const bool crossed = after == 0.0 || (before < 0.0) != (after < 0.0);
  if (!crossed) return 0;
  return before < 0.0 ? 1 : -1;
}

}  // namespace piezosim
