// One animated quantity: keys at times (in frames) and how to go between them, glTF's way
// (glTF 2.0 spec, "Animations" and appendix C): `step` holds a key until the next, `linear` mixes
// the two keys around the time (slerp along the shorter arc for rotations), `cubicspline` is the
// Hermite curve through the keys with their in/out tangents (rotations renormalised). Before the
// first key and after the last the track holds the end key's value.
#pragma once

#include <algorithm>
#include <vector>

#include "core/quaternion.h"
#include "core/vec.h"

namespace obscura {

enum class Interpolation { kStep, kLinear, kCubicSpline };

namespace detail {
inline float mix(float a, float b, float t) { return a + (b - a) * t; }
inline Vec3 mix(Vec3 a, Vec3 b, float t) { return a + (b - a) * t; }
inline Quat mix(Quat a, Quat b, float t) { return slerp(a, b, t); }
inline float finish(float v) { return v; }
inline Vec3 finish(Vec3 v) { return v; }
inline Quat finish(Quat q) { return normalize(q); }
}  // namespace detail

template <class T>
struct KeyframeTrack {
  Interpolation interpolation = Interpolation::kLinear;
  std::vector<double> times;  // frames, strictly increasing
  std::vector<T> values;      // one per time
  // `cubicspline` only, one per time: the curve's derivative per frame arriving at and leaving
  // each key (glTF's a_k and b_k, which are per second: divide by fps).
  std::vector<T> in_tangents, out_tangents;

  bool empty() const { return times.empty(); }

  T at(double frame) const {
    if (frame <= times.front()) return values.front();
    if (frame >= times.back()) return values.back();
    // The key k with times[k] <= frame < times[k + 1].
    const size_t k = static_cast<size_t>(std::upper_bound(times.begin(), times.end(), frame) - times.begin()) - 1;
    const double span = times[k + 1] - times[k];
    const float s = static_cast<float>((frame - times[k]) / span);
    switch (interpolation) {
      case Interpolation::kStep: return values[k];
      case Interpolation::kLinear: return detail::mix(values[k], values[k + 1], s);
      case Interpolation::kCubicSpline: {
        const float s2 = s * s, s3 = s2 * s, td = static_cast<float>(span);
        return detail::finish(values[k] * (2 * s3 - 3 * s2 + 1) + out_tangents[k] * (td * (s3 - 2 * s2 + s)) +
                              values[k + 1] * (-2 * s3 + 3 * s2) + in_tangents[k + 1] * (td * (s3 - s2)));
      }
    }
    return values[k];
  }
};

}  // namespace obscura
