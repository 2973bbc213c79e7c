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

class PathTracer final : public Integrator {
 public:
  explicit PathTracer(const IntegratorInputs& inputs);
  static std::vector<std::string> aovs() { return {"final", "direct", "indirect"}; }
  std::vector<std::string> aov_names() const override { return aovs(); }
  void trace(const Ray& camera_ray, uint64_t pixel, uint32_t sample, Rgb* aovs, RayCounts& counts) const override;

 private:
  IntegratorInputs in_;
  std::unique_ptr<Sampler> sampler_;
};

}  // namespace obscura
