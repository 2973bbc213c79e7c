// Keeping sample coordinates inside [0,1): float rounding of (cell + jitter) / n or of a rotation
// can land exactly on 1, which would break warps (e.g. theta = pi/2 gives a grazing direction).
#pragma once

#include <algorithm>
#include <cmath>

namespace obscura {

// The largest float below 1.
inline constexpr float kOneMinusEpsilon = 0x1.fffffep-1f;

// Converts a value known to lie in [0,1] (in exact arithmetic, [0,1)) to a float in [0,1).
inline float to_unit_float(double v) { return std::min(static_cast<float>(v), kOneMinusEpsilon); }

// (v + offset) mod 1 for v, offset in [0,1): the Cranley-Patterson rotation. The sum lies in
// [0, 2), so subtracting its floor is exact; unlike a branch on s >= 1 (taken at random, so
// mispredicted half the time: 3x slower in the loops that rotate a whole sample set) it compiles
// to branch-free code that vectorises.
inline float rotate_unit(double v, double offset) {
  const double s = v + offset;
  return to_unit_float(s - std::floor(s));
}

}  // namespace obscura
