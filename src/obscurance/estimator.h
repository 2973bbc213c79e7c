// Monte Carlo estimator of the obscurance W(P) (eq. 3.6, and eq. 4.3 with colour bleeding):
// cosine-distributed rays limited to dmax, each contributing ρ(d) (times R(Q) with colour
// bleeding), or 1 (Rave with colour bleeding) when nothing is hit within dmax. Rays that meet
// mirrors, glass or translucent surfaces follow obscurance/nondiffuse.h; scenes without such
// materials never leave the plain diffuse loop.
#pragma once

#include <cstdint>
#include <vector>

#include "accel/ray_scene.h"
#include "core/rgb.h"
#include "obscurance/falloff.h"
#include "obscurance/nondiffuse.h"
#include "sampling/sampler.h"

namespace obscura {

struct ObscuranceEstimate {
  Rgb w;          // mean of the ray values: the estimate of W(P)
  Rgb variance;   // sample variance of one ray's value (divide by rays for the mean's variance)
  uint32_t rays = 0;    // samples averaged
  uint32_t traced = 0;  // rays actually traced (directions below the surface are not)
  Rgb standard_error() const;
  // Mean and sample variance of `rays` values from their per-channel sums and sums of squares.
  static ObscuranceEstimate from_sums(const double sum[3], const double sum2[3], uint32_t rays, uint32_t traced);
};

// One point for ObscuranceEstimator::estimate_many: estimate(p, ng, ns, element, dimension).
struct ObscuranceQuery {
  Vec3 p, ng, ns;
  uint64_t element = 0;
};

// What estimate_many reuses from call to call (one per thread), so batches allocate nothing once
// warm. Its contents are the estimator's business.
struct ObscuranceScratch {
  RayStream stream;
  OcclusionStream occlusion;  // step rho
  std::vector<Vec2> u;
  std::vector<Vec3> directions;
  std::vector<float> dx, dy, dz;  // step rho's directions, one coordinate per array
  std::vector<uint32_t> sample;  // per ray: its index in its point's sample set
  std::vector<float> distance, rho;
  std::vector<Rgb> reflectivity;
  std::vector<uint8_t> outcome;
  std::vector<uint32_t> first_ray, traced;  // per point of the current stream
};

class ObscuranceEstimator {
 public:
  // `sampler.count()` is the number of rays per estimate. `open_value` is what a ray that meets
  // nothing within dmax contributes: Rave with colour bleeding, 1 without.
  ObscuranceEstimator(const RayScene& scene, const Falloff& falloff, const Sampler& sampler, float dmax,
                      bool color_bleeding, Rgb average_reflectivity, NonDiffuseSettings nondiffuse = {});

  // W at point `p` with geometric normal `ng` and shading normal `ns` (both on the side the
  // obscurance hemisphere faces). `element` seeds the sampler (pixel sample, texel, vertex).
  ObscuranceEstimate estimate(Vec3 p, Vec3 ng, Vec3 ns, uint64_t element, uint32_t dimension) const;

  // estimate() of `count` points, their rays generated together and traced in one RayStream:
  // 7-20 % faster per ray than one point per call for the 5-ray estimates of a render
  // (bench/ray_probe.cpp), because Embree's code stays warm. out[i] equals
  // estimate(queries[i]..., dimension) bit for bit where the scene traces streams ray by ray (all
  // but tiny scenes, see RayScene::intersect(RayStream&)); on tiny ones Embree's packet streams
  // can move a hit's t by a float ULP or two. The same queries in the same order always give the
  // same bits.
  void estimate_many(const ObscuranceQuery* queries, size_t count, uint32_t dimension, ObscuranceEstimate* out,
                     ObscuranceScratch& scratch) const;

  // What ray `index` of element `element` leaving `p` in direction `dir` contributes to the mean
  // estimate() takes, by the same steps as each of estimate()'s rays: the open value, rho(d)
  // (times R(Q) with colour bleeding), the followed value of a mirror, glass or translucent hit
  // (its lobe choices from `element`, `index` and `dimension`, as in estimate()), or 0 when `dir`
  // is below `ng`. Adds the rays it traces to `traced`. For estimators whose ray origins vary
  // (patches: eq. 3.6 over an area).
  Rgb ray_value(Vec3 p, Vec3 ng, Vec3 dir, uint64_t element, uint32_t index, uint32_t dimension, uint32_t& traced) const;

  float dmax() const { return dmax_; }
  bool color_bleeding() const { return color_bleeding_; }
  uint32_t rays_per_estimate() const { return sampler_.count(); }
  const NonDiffuseSettings& nondiffuse() const { return nondiffuse_; }

 private:
  // R(Q) at a hit, with the texture looked up only where the material has one.
  Rgb reflectivity_at(const Ray& ray, const Hit& hit) const;
  // The value of obscurance ray `index` whose first hit is on a non-diffuse object: one lobe per
  // hit, mirrors and glass followed per the policy. Adds the rays it traces to `traced`.
  Rgb follow(Ray ray, Hit hit, uint64_t element, uint32_t index, uint32_t dimension, uint32_t& traced) const;
  float rho(float d) const;
  // How a ray ended, and what it needs for its value: see estimate().
  enum Outcome : uint8_t { kBlocked, kOpen, kHit, kFollowed };
  // The outcome of a traced (non-step) ray given Embree's answer; fills `distance` for kHit and
  // `reflectivity` for kHit with colour bleeding and for kFollowed (the followed value).
  Outcome classify(const Ray& ray, bool found, const Hit& hit, uint64_t element, uint32_t index, uint32_t dimension,
                   uint32_t& traced, float& distance, Rgb& reflectivity) const;
  // A ray's contribution to the mean from its outcome.
  Rgb value(Outcome outcome, float rho, const Rgb& reflectivity) const {
    if (outcome == kOpen) return open_value_;
    if (outcome == kHit) return color_bleeding_ ? reflectivity * rho : Rgb(rho);
    if (outcome == kFollowed) return reflectivity;
    return Rgb(0.0f);
  }

  const RayScene& scene_;
  const Falloff& falloff_;
  const Sampler& sampler_;
  float dmax_;
  bool color_bleeding_;
  Rgb open_value_;
  NonDiffuseSettings nondiffuse_;
  std::vector<uint8_t> special_;  // per object: its material is not purely diffuse
  struct ObjectReflectivity {
    Rgb constant;   // R of an untextured diffuse material
    bool textured;  // else: look R up at the hit's uv
  };
  // Per object, from its material only: the same at every pose, so an estimator stays valid when
  // the ray scene's dynamic objects move (RayScene::set_transform).
  std::vector<ObjectReflectivity> reflectivity_;
  bool any_special_ = false;
};

}  // namespace obscura
