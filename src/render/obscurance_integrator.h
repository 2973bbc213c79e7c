// Ray-traced obscurances (dissertation 6.1, fig. 6.1): at each diffuse hit, direct light by shadow
// rays plus indirect light R(P) * IA * W(P) from Nobs obscurance rays; mirrors and glass are
// followed recursively; obscurance rays meeting them follow 6.2.2 (obscurance/nondiffuse.h), and
// solid translucent materials show inner obscurances (6.2.3). AOVs: final, obscurance, diffuse, direct, indirect, specular.
#pragma once

#include <memory>
#include <optional>

#include "obscurance/adaptive_estimator.h"
#include "obscurance/estimator.h"
#include "render/integrator.h"

namespace obscura {

class ObscuranceIntegrator final : public Integrator {
 public:
  explicit ObscuranceIntegrator(const IntegratorInputs& inputs);
  static std::vector<std::string> aovs() { return {"final", "obscurance", "diffuse", "direct", "indirect", "specular"}; }
  std::vector<std::string> aov_names() const override { return aovs(); }
  void trace(const Ray& camera_ray, uint64_t pixel, uint32_t sample, Rgb* aovs, RayCounts& counts) const override;
  // Follows every path of the batch first, then estimates all their obscurances together (W
  // enters the image linearly, so it can wait), their rays traced together (RayStream).
  void trace_many(const CameraSample* samples, size_t count, Rgb* aovs, RayCounts& counts) const override;
  // The W that trace() estimates at the first hits of `samples` (front side, same rays, traced as
  // one stream), with those hits in `hits`; out[i] nullopt where it estimates none there. For the
  // sparse cache (--sparse).
  void first_hit_obscurance(const CameraSample* samples, size_t count, std::optional<ObscuranceEstimate>* out,
                            SurfacePoint* hits) const;

 private:
  // An obscurance estimate a path asked for, and where R(P) IA W goes in its sample's AOVs.
  struct PendingObscurance {
    uint32_t sample;    // in the batch
    Rgb reflected;      // R(P) x IA: indirect light per unit of W
    Rgb throughput;     // of the path up to this hit
    bool primary;       // the camera ray's own hit: also the indirect (and obscurance) AOVs
    bool front;         // the hit's reflection side (not its diffuse transmission)
  };
  struct Batch;
  // One path; obscurance estimates go to `batch` instead of being computed here (except adaptive
  // ones, whose ray count is not known in advance).
  void trace_path(const CameraSample& cs, uint32_t index, Rgb* aovs, RayCounts& counts, Batch& batch) const;

  // Light from the important secondary reflectors (4.4): the first bounce, from every visible VPL.
  // `element` picks the systematic subset of VPLs visited (obscurance.vpl_samples).
  Rgb expanded_direct(Vec3 p, Vec3 ng, Vec3 ns, Rgb r, uint64_t element, RayCounts& counts) const;

  IntegratorInputs in_;
  std::unique_ptr<Sampler> pixel_sampler_, obscurance_sampler_, inner_sampler_;
  std::unique_ptr<Falloff> falloff_;
  std::unique_ptr<ObscuranceEstimator> estimator_;
  std::unique_ptr<AdaptiveObscuranceEstimator> adaptive_;  // set with obscurance.target_error
};

}  // namespace obscura
