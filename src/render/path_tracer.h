// Reference path tracer on the same scene, materials and ray queries: next-event estimation with
// multiple importance sampling against the lobe's own sampling (cosine for diffuse, the Phong lobe
// for glossy) for area lights, one lobe chosen per bounce by its fraction, Russian roulette by the
// chosen lobe's sample weight.
// AOVs: final, direct (emission and one-bounce light), indirect (the rest).
#pragma once

#include <memory>

#include "render/integrator.h"
#include "sampling/sampler.h"

namespace obscura {

// What arrives along a ray leaving a path's first vertex (camera reuse, render/path_reuse.h):
// `emitted`, the front-side emission of the surface it meets, unweighted, with the solid-angle
// density at which light sampling picks that point (0 if it is no area light); `beyond`,
// everything that surface reflects, from bounce 1 on as trace() follows it.
struct PathContinuation {
  Rgb emitted{0.0f}, beyond{0.0f};
  float emitter_light_pdf = 0;
};

class PathTracer final : public Integrator {
 public:
  explicit PathTracer(const IntegratorInputs& inputs);
  static std::vector<std::string> aovs() { return {"final", "direct", "indirect"}; }
  std::vector<std::string> aov_names() const override { return aovs(); }
  void trace(const Ray& camera_ray, uint64_t pixel, uint32_t sample, Rgb* aovs, RayCounts& counts) const override;
  // trace() without the emission of the first surface met (camera reuse weighs that apart), and
  // without counting a camera ray.
  void trace_reflected(const Ray& camera_ray, uint64_t pixel, uint32_t sample, Rgb* aovs, RayCounts& counts) const;
  // The path from bounce 1 on, along `ray` leaving the first hit of sample (pixel, sample).
  PathContinuation continue_path(const Ray& ray, uint64_t pixel, uint32_t sample, RayCounts& counts) const;

 private:
  // The path loop from `first_depth`: add(depth, value) for each contribution (depth 1 or less:
  // direct light). `first_emission`: whether the first surface's own emission counts;
  // `first_emitter_pdf`, when given, gets the light-sampling density of that surface.
  template <typename Add>
  void walk(Ray ray, uint64_t pixel, uint32_t sample, uint32_t first_depth, bool first_emission, const Add& add,
            float* first_emitter_pdf, RayCounts& counts) const;

  IntegratorInputs in_;
  std::unique_ptr<Sampler> sampler_;
};

}  // namespace obscura
