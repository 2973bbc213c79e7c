#include "sampling/warp.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace obscura {

float cosine_hemisphere_pdf(float cos_theta) { return cos_theta > 0 ? cos_theta * std::numbers::inv_pi_v<float> : 0; }

Vec3 uniform_sphere(Vec2 u) {
  const float z = 1 - 2 * u.x;
  const float r = std::sqrt(std::max(0.0f, 1 - z * z));
  const float phi = 2 * std::numbers::pi_v<float> * u.y;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

float uniform_sphere_pdf() { return 0.25f * std::numbers::inv_pi_v<float>; }

Vec2 uniform_triangle(Vec2 u) {
  // Heitz 2019: fold the square onto the triangle along its diagonal, shearing the half that
  // falls outside back in; both halves map with constant Jacobian.
  if (u.y > u.x) {
    const float b1 = u.x / 2;
    return {b1, u.y - b1};
  }
  const float b2 = u.y / 2;
  return {u.x - b2, b2};
}

}  // namespace obscura
