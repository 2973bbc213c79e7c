// Closed-form obscurances of the analytic scenes (support/analytic_scenes.h), shared by the
// estimator's and the bake's tests.
#pragma once

#include <cmath>
#include <string>

#include "obscurance/nondiffuse.h"

namespace obscura::testing {

// Under a parallel plane at height h, a cosine-distributed ray at cos(theta) = mu meets the plane
// at d = h / mu. With u = mu^2 uniform on [0,1] and a = h / dmax, the ray reaches dmax unhit when
// u < a^2, so W = a^2 * open + R * integral_{a^2}^1 rho(a dmax / sqrt(u)) du.
inline double plane_hit_integral(const std::string& rho, double a) {
  if (rho == "step") return 0.0;
  if (rho == "sqrt") return 4.0 / 3.0 * (std::sqrt(a) - a * a);
  if (rho == "linear") return 2.0 * a * (1.0 - a);
  // exp: no elementary antiderivative; Simpson's rule on a smooth integrand is exact to 1e-10.
  const int n = 20000;
  const double lo = a * a, step = (1.0 - lo) / n;
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const double u = lo + i * step;
    const double f = 1.0 - std::exp(-a / std::sqrt(u));
    sum += f * (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2));
  }
  return sum * step / 3.0;
}

// W under the plane: `open` is Rave (colour bleeding) or 1, `r` the plane's reflectivity or 1.
inline double plane_obscurance(const std::string& rho, double h, double dmax, double r, double open) {
  const double a = h / dmax;
  return a * a * open + r * plane_hit_integral(rho, a);
}

// Inside a sphere of radius R, a ray at cos(theta) = mu from the normal travels the chord
// d = 2 R mu. With b = dmax / (2R) <= 1 and u = mu^2 uniform: sqrt rho gives
// W = R_s * (4/5) b^2 + (1 - b^2) * open; step gives W = (1 - b^2) * open.
inline double sphere_obscurance(const std::string& rho, double radius, double dmax, double r, double open) {
  const double b = dmax / (2.0 * radius);
  const double hit_part = rho == "sqrt" ? 0.8 * b * b : 0.0;
  return r * hit_part + (1 - b * b) * open;
}

// A diffuse floor (reflectivity `r`, or 1 without colour bleeding) under a mirror ceiling at
// height h (issue 4): a ray at cos(theta) = mu meets the mirror at h / mu and, reflected, the
// floor at 2h / mu. Policy (b) sums the segments: the diffuse formula for a plane at height 2h.
// Policy (a) keeps rho of the first segment (the second is as long, so it always reaches the
// floor): the formula at height h. Policy (c): every ray gives the open value. The ambient
// occlusion beside it is the same with rho "step", r = 1 and open = 1.
inline double mirror_ceiling_obscurance(NonDiffusePolicy policy, const std::string& rho, double h, double dmax, double r,
                                        double open) {
  switch (policy) {
    case NonDiffusePolicy::kReflectSum: return plane_obscurance(rho, 2 * h, dmax, r, open);
    case NonDiffusePolicy::kReflectDistance: return plane_obscurance(rho, h, dmax, r, open);
    case NonDiffusePolicy::kAmbient: return open;
  }
  return 0;
}

}  // namespace obscura::testing
