#include "geometry/phong_lobe.h"

#include <cmath>

#include "core/frame.h"

namespace obscura {

namespace {
constexpr float kInvTwoPi = 0.159154943091895f;
constexpr float kTwoPi = 6.28318530717959f;
}  // namespace

float PhongLobe::eval(Vec3 wo, Vec3 wi, Vec3 n) const {
  if (!(dot(wi, n) > 0)) return 0;
  const float c = dot(wi, reflect(wo, n));
  return c > 0 ? (exponent_ + 2) * kInvTwoPi * std::pow(c, exponent_) : 0.0f;
}

float PhongLobe::pdf(Vec3 wo, Vec3 wi, Vec3 n) const {
  const float c = dot(wi, reflect(wo, n));
  return c > 0 ? (exponent_ + 1) * kInvTwoPi * std::pow(c, exponent_) : 0.0f;
}

Vec3 PhongLobe::sample(Vec3 wo, Vec3 n, Vec2 u) const {
  const float cos_alpha = std::pow(u.x, 1.0f / (exponent_ + 1));
  const float sin_alpha = std::sqrt(std::max(0.0f, 1 - cos_alpha * cos_alpha));
  const float phi = kTwoPi * u.y;
  const Vec3 local(sin_alpha * std::cos(phi), sin_alpha * std::sin(phi), cos_alpha);
  return normalize(Frame(reflect(wo, n)).to_world(local));
}

}  // namespace obscura
