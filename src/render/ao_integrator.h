// Ambient occlusion as pbrt-v4's "ambientocclusion" integrator computes it, for comparing with
// other tools: at the first hit, cosine-sampled rays about the normal facing the viewer, value 1
// for each ray unoccluded within maxdistance, averaged. No lights, no colour. AOV: final.
// A batch of camera samples is traced as two streams: the camera rays (coherent, a pixel's samples
// together), then every AO ray of the batch as Embree ray packets (accel/ray_stream.h).
#pragma once

#include <memory>

#include "render/integrator.h"
#include "sampling/sampler.h"

namespace obscura {

class AoIntegrator final : public Integrator {
 public:
  explicit AoIntegrator(const IntegratorInputs& inputs);
  static std::vector<std::string> aovs() { return {"final"}; }
  std::vector<std::string> aov_names() const override { return aovs(); }
  void trace(const Ray& camera_ray, uint64_t pixel, uint32_t sample, Rgb* aovs, RayCounts& counts) const override;
  void trace_many(const CameraSample* samples, size_t count, Rgb* aovs, RayCounts& counts) const override;

 private:
  IntegratorInputs in_;
  std::unique_ptr<Sampler> sampler_;
  float max_distance_;
};

}  // namespace obscura
