#include "obscurance/estimator.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/frame.h"
#include "core/no_init.h"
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
  if (!m.color_texture) return m.color * m.diffuse;  // no need for the hit's uv
  return m.diffuse_reflectivity(scene_.surface(ray, hit).uv);
}

Rgb ObscuranceEstimator::ray_value(Vec3 p, Vec3 ng, Vec3 dir) const {
  if (!(dot(dir, ng) > 0)) return Rgb(0.0f);
  const Ray ray{offset_origin(p, ng), dir, dmax_};
  if (falloff_.is_step()) return scene_.occluded(ray) ? Rgb(0.0f) : open_value_;
  Hit hit;
  if (!scene_.intersect(ray, &hit)) return open_value_;
  const float rho = falloff_(hit.t, dmax_);
  return color_bleeding_ ? reflectivity_at(ray, hit) * rho : Rgb(rho);
}

ObscuranceEstimate ObscuranceEstimator::estimate(Vec3 p, Vec3 ng, Vec3 ns, uint64_t element,
                                                 uint32_t dimension) const {
  const Frame frame(ns);
  const uint32_t n = sampler_.count();
  constexpr uint32_t kStack = 64;
  NoInit<Vec2> stack[kStack];
  static_assert(sizeof(NoInit<Vec2>) == sizeof(Vec2));
  std::vector<Vec2> heap(n > kStack ? n : 0);
  Vec2* u = n > kStack ? heap.data() : &stack[0].value;
  sampler_.get_2d_unordered_set(element, dimension, u);  // W is a sum: the order of rays is free
  // Plain sums: values lie in [0, 1], so sum and sum of squares in double lose nothing.
  // (Tried for the rays of one point: Embree's 8-wide packets, 25% slower; rtcIntersect1M
  // streams, 45% slower. Single rays it is.)
  double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
  const Vec3 origin = offset_origin(p, ng);  // every traced direction is on the side of ng
  const bool step = falloff_.is_step();
  uint32_t traced = 0;
  constexpr uint32_t kBatch = 16;
  NoInit<Vec3> dirs[kBatch];
  NoInit<Rgb> reflectivity[kBatch];
  float distance[kBatch], rho[kBatch];
  // What a ray contributes: open (nothing within dmax), a hit (rho, times R(Q) with colour
  // bleeding) or blocked (below the surface, or any hit for step rho): 0.
  enum Outcome : uint8_t { kBlocked, kOpen, kHit };
  Outcome outcome[kBatch];
  for (uint32_t first = 0; first < n; first += kBatch) {
    const uint32_t count = std::min(kBatch, n - first);
    // Directions first, in a loop of plain arithmetic the compiler vectorises; then the rays;
    // then rho for the whole batch; then the sums.
    for (uint32_t k = 0; k < count; ++k) dirs[k].value = frame.to_world(cosine_hemisphere(u[first + k]));
    for (uint32_t k = 0; k < count; ++k) {
      distance[k] = dmax_;
      outcome[k] = kBlocked;
      if (!(dot(dirs[k].value, ng) > 0)) continue;  // below the geometric surface: blocked by itself
      const Ray ray{origin, dirs[k].value, dmax_};
      ++traced;
      Hit hit;
      if (step) {
        outcome[k] = scene_.occluded(ray) ? kBlocked : kOpen;
      } else if (!scene_.intersect(ray, &hit)) {
        outcome[k] = kOpen;
      } else {
        outcome[k] = kHit;
        distance[k] = hit.t;
        if (color_bleeding_) reflectivity[k].value = reflectivity_at(ray, hit);
      }
    }
    if (!step) falloff_.evaluate(distance, count, dmax_, rho);
    for (uint32_t k = 0; k < count; ++k) {
      Rgb value(0.0f);
      if (outcome[k] == kOpen) value = open_value_;
      else if (outcome[k] == kHit) value = color_bleeding_ ? reflectivity[k].value * rho[k] : Rgb(rho[k]);
      for (int c = 0; c < 3; ++c) {
        sum[c] += value[c];
        sum2[c] += double(value[c]) * value[c];
      }
    }
  }
  ObscuranceEstimate e;
  e.rays = n;
  e.traced = traced;
  for (int c = 0; c < 3; ++c) {
    const double mean = sum[c] / n;
    e.w[c] = static_cast<float>(mean);
    e.variance[c] = n > 1 ? static_cast<float>(std::max(0.0, sum2[c] - n * mean * mean) / (n - 1)) : 0.0f;
  }
  return e;
}

}  // namespace obscura
