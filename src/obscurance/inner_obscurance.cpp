#include "obscurance/inner_obscurance.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/frame.h"
#include "sampling/warp.h"

namespace obscura {

float InnerObscuranceEstimate::standard_error() const { return rays ? std::sqrt(variance / rays) : 0.0f; }

float inner_gamma(float d, float dmax) { return d < dmax ? 1.0f - std::sqrt(d / dmax) : 0.0f; }

InnerObscuranceEstimate estimate_inner_obscurance(const RayScene& scene, const Sampler& sampler, Vec3 p, Vec3 ng_in,
                                                  Vec3 ns_in, float inner_dmax, uint64_t element, uint32_t dimension) {
  const uint32_t n = sampler.count();
  std::vector<Vec2> u(n);
  sampler.get_2d_unordered_set(element, dimension, u.data());
  const Frame frame(ns_in);
  const Vec3 origin = offset_origin(p, ng_in);
  double sum = 0, sum2 = 0;
  InnerObscuranceEstimate e;
  for (uint32_t i = 0; i < n; ++i) {
    const Vec3 dir = frame.to_world(cosine_hemisphere(u[i]));
    if (!(dot(dir, ng_in) > 0)) continue;  // would leave the object at once: gamma of nothing = 0
    ++e.traced;
    Hit hit;
    const float g = scene.intersect(Ray{origin, dir, inner_dmax}, &hit) ? inner_gamma(hit.t, inner_dmax) : 0.0f;
    sum += g;
    sum2 += double(g) * g;
  }
  e.rays = n;
  const double mean = sum / n;
  e.g = static_cast<float>(mean);
  e.variance = n > 1 ? static_cast<float>(std::max(0.0, sum2 - n * mean * mean) / (n - 1)) : 0.0f;
  return e;
}

}  // namespace obscura
