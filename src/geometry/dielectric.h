// Smooth dielectric interface: Fresnel reflectance and Snell refraction.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/vec.h"

namespace obscura {

// Unpolarised Fresnel reflectance for light arriving at cosine `cos_i` (> 0) from the side with
// relative index `eta` = n_transmitted / n_incident. Returns 1 for total internal reflection.
inline float fresnel_dielectric(float cos_i, float eta) {
  cos_i = std::clamp(cos_i, 0.0f, 1.0f);
  const float sin2_t = (1.0f - cos_i * cos_i) / (eta * eta);
  if (sin2_t >= 1.0f) return 1.0f;
  const float cos_t = std::sqrt(1.0f - sin2_t);
  const float rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
  const float rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  return 0.5f * (rs * rs + rp * rp);
}

// Refracts `wo` (pointing away from the surface, on the side of `n`) into the other side.
// Returns false on total internal reflection.
inline bool refract(Vec3 wo, Vec3 n, float eta, Vec3* wt) {
  const float cos_i = dot(wo, n);
  const float sin2_t = std::max(0.0f, 1.0f - cos_i * cos_i) / (eta * eta);
  if (sin2_t >= 1.0f) return false;
  const float cos_t = std::sqrt(1.0f - sin2_t);
  *wt = normalize(-wo / eta + n * (cos_i / eta - cos_t));
  return true;
}

}  // namespace obscura
