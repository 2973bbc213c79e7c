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

class ObscuranceEstimator {
 public:
  // `sampler.count()` is the number of rays per estimate. `open_value` is what a ray that meets
  // nothing within dmax contributes: Rave with colour bleeding, 1 without.
  ObscuranceEstimator(const RayScene& scene, const Falloff& falloff, const Sampler& sampler, float dmax,
                      bool color_bleeding, Rgb average_reflectivity, NonDiffuseSettings nondiffuse = {});

  // W at point `p` with geometric normal `ng` and shading normal `ns` (both on the side the
  // obscurance hemisphere faces). `element` seeds the sampler (pixel sample, texel, vertex).
  ObscuranceEstimate estimate(Vec3 p, Vec3 ng, Vec3 ns, uint64_t element, uint32_t dimension) const;

  // What one ray leaving `p` in direction `dir` contributes to the mean estimate() takes: the
  // open value, rho(d) (times R(Q) with colour bleeding), or 0 when `dir` is below `ng` or, for
  // step rho, anything is hit. For estimators whose ray origins vary (patches: eq. 3.6 over an area).
  Rgb ray_value(Vec3 p, Vec3 ng, Vec3 dir) const;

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

  const RayScene& scene_;
  const Falloff& falloff_;
  const Sampler& sampler_;
  float dmax_;
  bool color_bleeding_;
  Rgb open_value_;
  NonDiffuseSettings nondiffuse_;
  std::vector<uint8_t> special_;  // per object: its material is not purely diffuse
  bool any_special_ = false;
};

}  // namespace obscura
