#include "obscurance/estimator.h"

#include <cmath>

#include "core/frame.h"
#include "sampling/warp.h"

namespace obscura {

Rgb ObscuranceEstimate::standard_error() const {
  if (rays == 0) return Rgb(0.0f);
  return {std::sqrt(variance.r / rays), std::sqrt(variance.g / rays), std::sqrt(variance.b / rays)};
}

ObscuranceEstimator::ObscuranceEstimator(const RayScene& scene, const Falloff& falloff, const Sampler& sampler,
                                         float dmax, bool color_bleeding, Rgb average_reflectivity)
    : scene_(scene),
      falloff_(falloff),
      sampler_(sampler),
      dmax_(dmax),
      color_bleeding_(color_bleeding),
      open_value_(color_bleeding ? average_reflectivity : Rgb(1.0f)) {}

Rgb ObscuranceEstimator::reflectivity_at(const Ray& ray, const Hit& hit) const {
  const Material& m = scene_.material(scene_.scene().objects[hit.object].material);
  if (!m.color_texture) return m.color * m.diffuse;
  return m.diffuse_reflectivity(scene_.surface(ray, hit).uv);
}

ObscuranceEstimate ObscuranceEstimator::estimate(Vec3 p, Vec3 ng, Vec3 ns, uint64_t element,
                                                 uint32_t dimension) const {
  const Frame frame(ns);
  const uint32_t n = sampler_.count();
  // Welford's running mean and variance: one pass, numerically stable.
  double mean[3] = {0, 0, 0}, m2[3] = {0, 0, 0};
  for (uint32_t i = 0; i < n; ++i) {
    const Vec3 dir = frame.to_world(cosine_hemisphere(sampler_.get_2d(element, i, dimension)));
    Rgb value(0.0f);  // a direction below the geometric surface is blocked by the surface itself
    if (dot(dir, ng) > 0) {
      const Ray ray = spawn_ray(p, ng, dir, dmax_);
      if (falloff_.is_step()) {
        if (!scene_.occluded(ray)) value = open_value_;
      } else {
        Hit hit;
        if (!scene_.intersect(ray, &hit)) {
          value = open_value_;
        } else {
          const float rho = falloff_(hit.t, dmax_);
          value = color_bleeding_ ? reflectivity_at(ray, hit) * rho : Rgb(rho);
        }
      }
    }
    for (int c = 0; c < 3; ++c) {
      const double delta = value[c] - mean[c];
      mean[c] += delta / (i + 1);
      m2[c] += delta * (value[c] - mean[c]);
    }
  }
  ObscuranceEstimate e;
  e.rays = n;
  for (int c = 0; c < 3; ++c) {
    e.w[c] = static_cast<float>(mean[c]);
    e.variance[c] = n > 1 ? static_cast<float>(m2[c] / (n - 1)) : 0.0f;
  }
  return e;
}

}  // namespace obscura
