// The glossy lobe: normalised modified Phong (Lafortune and Willems 1994), the BRDF of the
// dissertation's glossy vase (7.1.3). With reflectance ks, exponent e and r the mirror direction
// of wo about n:
//   f(wo, wi) = ks (e + 2) / (2 pi) cos^e(alpha),  cos(alpha) = max(0, dot(wi, r)),
// which reflects ks at normal incidence and less towards grazing (the lobe is cut by the
// horizon), so it never creates energy. Sampled by cos^e(alpha) around r; samples below the
// surface are the caller's to reject (they carry no light: the lost energy is absorbed).
#pragma once

#include "core/vec.h"

namespace obscura {

class PhongLobe {
 public:
  explicit PhongLobe(float exponent) : exponent_(exponent) {}

  // f / ks for unit wo, wi, n (wo and n on the same side); 0 where wi lies below the surface.
  float eval(Vec3 wo, Vec3 wi, Vec3 n) const;
  // Solid-angle density of sample() at wi: (e + 1) / (2 pi) cos^e(alpha), over the whole sphere
  // (0 where alpha > 90 degrees).
  float pdf(Vec3 wo, Vec3 wi, Vec3 n) const;
  // A direction around the mirror direction of wo, cos(alpha) = u.x^(1 / (e + 1)); may lie
  // below the surface.
  Vec3 sample(Vec3 wo, Vec3 n, Vec2 u) const;
  // f cos(theta_i) / pdf for a sample above the surface, per unit ks: (e + 2) / (e + 1) cos(theta_i).
  float sample_weight(Vec3 wi, Vec3 n) const { return (exponent_ + 2) / (exponent_ + 1) * dot(wi, n); }

 private:
  float exponent_;
};

}  // namespace obscura
