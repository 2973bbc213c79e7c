// Maps from [0,1)^2 to directions and positions. Each preserves stratification: neighbouring
// inputs give neighbouring outputs, so well-spread point sets stay well spread.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/vec.h"

namespace obscura {

// Dissertation eq 4.7: phi = 2 pi u.x, theta = arcsin sqrt(u.y). Local frame, z = normal.
// Density cos(theta) / pi per solid angle; z > 0 for every u in [0,1)^2.
inline Vec3 cosine_hemisphere(Vec2 u);
float cosine_hemisphere_pdf(float cos_theta);  // 0 below the horizon

// Uniform on the unit sphere, density 1 / (4 pi): z = 1 - 2 u.x, phi = 2 pi u.y.
Vec3 uniform_sphere(Vec2 u);
float uniform_sphere_pdf();

// Area-uniform barycentrics (b1, b2) of vertices 1 and 2 (vertex 0 gets 1 - b1 - b2), by the
// low-distortion square-to-triangle map of Heitz (2019), which keeps grid cells compact.
Vec2 uniform_triangle(Vec2 u);

// sin and cos of 2 pi t for t in [0, 1), to within 4e-7 (measured against libm in the tests): reduced to [-pi/4, pi/4] around the
// nearest quarter turn and evaluated by Taylor polynomials. Inline and branch-free so the loops
// that turn a whole sample set into directions vectorise; libm's sincosf was a third of the
// per-ray cost outside Embree.
inline void sincos_2pi(float t, float* s, float* c) {
  const float quarter = std::nearbyint(4.0f * t);
  const float a = 2.0f * 3.14159265358979f * (t - 0.25f * quarter);
  const float a2 = a * a;
  // Taylor terms to a^9 and a^10: truncation below 2e-9 on [-pi/4, pi/4], the rest is rounding.
  const float sa = a * (1.0f + a2 * (-1.0f / 6 + a2 * (1.0f / 120 + a2 * (-1.0f / 5040 + a2 * (1.0f / 362880)))));
  const float ca =
      1.0f + a2 * (-0.5f + a2 * (1.0f / 24 + a2 * (-1.0f / 720 + a2 * (1.0f / 40320 + a2 * (-1.0f / 3628800)))));
  // Quarter turn q: (cos, sin) = (ca, sa), (-sa, ca), (-ca, -sa), (sa, -ca); as arithmetic on
  // q's bits rather than selects, so that loops over many points vectorise.
  const int q = static_cast<int>(quarter) & 3;
  const float odd = static_cast<float>(q & 1);
  const float cos_sign = static_cast<float>(1 - 2 * (((q + 1) >> 1) & 1));
  const float sin_sign = static_cast<float>(1 - 2 * ((q >> 1) & 1));
  *c = cos_sign * (ca + odd * (sa - ca));
  *s = sin_sign * (sa + odd * (ca - sa));
}

inline Vec3 cosine_hemisphere(Vec2 u) {
  float s, c;
  sincos_2pi(u.x, &s, &c);                                     // phi = 2 pi xi1
  const float sin_theta = std::sqrt(u.y);                      // theta = arcsin sqrt(xi2)
  const float cos_theta = std::sqrt(std::max(0.0f, 1 - u.y));  // > 0 since u.y < 1
  return {c * sin_theta, s * sin_theta, cos_theta};
}

}  // namespace obscura
