// Inner obscurances of a translucent material (dissertation 6.2.3, eq. 6.1):
//   I(P) = (1/pi) a(P) Rave IA \int gamma(d(P, w)) cos(theta) dw,  gamma(d) = 1 - sqrt(d / dmax_m),
// where d is the distance from P to the object's boundary along w, from the inside, and dmax_m is
// the material's own distance at which light is fully absorbed. This estimates the integral part,
// G(P) = (1/pi) \int gamma cos = the mean of gamma over cosine-distributed rays into the object
// (rays that leave nothing within dmax_m give gamma = 0). Thin parts glow more than thick ones.
#pragma once

#include <cstdint>

#include "accel/ray_scene.h"
#include "core/rgb.h"
#include "sampling/sampler.h"

namespace obscura {

struct InnerObscuranceEstimate {
  float g = 0;         // mean of gamma over the rays: the estimate of G(P), in [0, 1]
  float variance = 0;  // sample variance of one ray's gamma
  uint32_t rays = 0, traced = 0;
  float standard_error() const;
};

// gamma(d) = 1 - sqrt(d / dmax) for d < dmax, 0 beyond.
float inner_gamma(float d, float dmax);

// G at point `p` of a surface whose inside lies on the side of `ng_in` / `ns_in` (geometric and
// shading normals pointing into the object). `element` and `dimension` seed the sampler, whose
// count() is the number of rays.
InnerObscuranceEstimate estimate_inner_obscurance(const RayScene& scene, const Sampler& sampler, Vec3 p, Vec3 ng_in,
                                                  Vec3 ns_in, float inner_dmax, uint64_t element, uint32_t dimension);

}  // namespace obscura
