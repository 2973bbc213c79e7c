// Unit quaternions for rotations that are interpolated (keyframe tracks): (x, y, z, w) in glTF's
// order, w the scalar part.
#pragma once

#include <cmath>

#include "core/transform.h"
#include "core/vec.h"

namespace obscura {

struct Quat {
  float x = 0, y = 0, z = 0, w = 1;  // identity
  constexpr Quat() = default;
  constexpr Quat(float x_, float y_, float z_, float w_) : x(x_), y(y_), z(z_), w(w_) {}
  constexpr Quat operator+(Quat o) const { return {x + o.x, y + o.y, z + o.z, w + o.w}; }
  constexpr Quat operator-(Quat o) const { return {x - o.x, y - o.y, z - o.z, w - o.w}; }
  constexpr Quat operator*(float s) const { return {x * s, y * s, z * s, w * s}; }
  constexpr Quat operator-() const { return {-x, -y, -z, -w}; }
  constexpr bool operator==(const Quat& o) const = default;
  // Hamilton product: the rotation `o` first, then this one.
  constexpr Quat operator*(Quat o) const {
    return {w * o.x + x * o.w + y * o.z - z * o.y, w * o.y - x * o.z + y * o.w + z * o.x,
            w * o.z + x * o.y - y * o.x + z * o.w, w * o.w - x * o.x - y * o.y - z * o.z};
  }

  // Rotation by `degrees` about `axis` (right-handed, as Transform::rotate).
  static Quat from_axis_angle(float degrees, Vec3 axis) {
    const Vec3 u = normalize(axis);
    const double half = degrees * 3.14159265358979323846 / 360.0;
    const float s = static_cast<float>(std::sin(half));
    return {u.x * s, u.y * s, u.z * s, static_cast<float>(std::cos(half))};
  }
};

constexpr float dot(Quat a, Quat b) { return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w; }
inline float length(Quat q) { return std::sqrt(dot(q, q)); }
inline Quat normalize(Quat q) { return q * (1.0f / length(q)); }

// Spherical linear interpolation along the shorter arc (q and -q are the same rotation, so b is
// flipped when the two are more than 90 degrees apart in quaternion space).
inline Quat slerp(Quat a, Quat b, float t) {
  double c = dot(a, b);
  if (c < 0) b = -b, c = -c;
  if (c > 0.9995) return normalize(a + (b - a) * t);  // nearly equal: the chord is the arc
  const double theta = std::acos(c), s = std::sin(theta);
  const float wa = static_cast<float>(std::sin((1 - t) * theta) / s), wb = static_cast<float>(std::sin(t * theta) / s);
  return normalize(a * wa + b * wb);
}

// The rotation matrix of a unit quaternion.
inline Transform rotation_transform(Quat q) {
  const float x = q.x, y = q.y, z = q.z, w = q.w;
  return Transform::from_rows({{{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w), 0},
                                {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w), 0},
                                {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y), 0}}});
}

// glTF's node transform: scale, then rotate, then translate.
inline Transform trs_transform(Vec3 translate, Quat rotate, Vec3 scale) {
  return Transform::translate(translate) * rotation_transform(rotate) * Transform::scale(scale);
}

}  // namespace obscura
