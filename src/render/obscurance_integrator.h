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
#include "render/recorded_paths.h"

namespace obscura {

class ObscuranceIntegrator final : public Integrator {
 public:
  explicit ObscuranceIntegrator(const IntegratorInputs& inputs);
  static std::vector<std::string> aovs() { return {"final", "obscurance", "diffuse", "direct", "indirect", "specular"}; }
  std::vector<std::string> aov_names() const override { return aovs(); }
  void trace(const Ray& camera_ray, uint64_t pixel, uint32_t sample, Rgb* aovs, RayCounts& counts) const override;
  // record_many() then shade_many() with this integrator's own lights and ambient term.
  void trace_many(const CameraSample* samples, size_t count, Rgb* aovs, RayCounts& counts) const override;
  // The light-independent half (render/recorded_paths.h): follows every path of the batch, then
  // estimates all their obscurances together, their rays traced as one stream (RayStream), and
  // appends the samples to `paths`.
  void record_many(const CameraSample* samples, size_t count, RecordedPaths& paths, RayCounts& counts) const;
  // The other half: the AOVs of samples paths[first .. first + count) (recorded from `samples`),
  // lit by `lighting`'s lights, ambient term (Rave, IA or its field), VPLs and material emissions.
  // `lighting.scene` must have the recording's geometry; only its lights and emissions may differ.
  // Direct light draws the same light samples as trace_many, so a recording lit by the inputs it
  // was made with gives trace_many's values bit for bit. With `shadow_memo` (lighting.lights.
  // memo_slots() slots per side of `paths`, kept from frame to frame) shadow rays that earlier
  // frames traced towards the same light points are answered from it: the same bits, fewer rays.
  void shade_many(const CameraSample* samples, size_t count, const RecordedPaths& paths, size_t first,
                  const IntegratorInputs& lighting, Rgb* aovs, RayCounts& counts,
                  ShadowMemoSlot* shadow_memo = nullptr) const;
  const IntegratorInputs& inputs() const { return in_; }
  // The W that trace() estimates at the first hits of `samples` (front side, same rays, traced as
  // one stream), with those hits in `hits`; out[i] nullopt where it estimates none there. For the
  // sparse cache (--sparse).
  void first_hit_obscurance(const CameraSample* samples, size_t count, std::optional<ObscuranceEstimate>* out,
                            SurfacePoint* hits) const;

 private:
  struct Batch;
  // One path into `paths`; obscurance estimates go to `batch` (the side they fill) instead of
  // being computed here, except adaptive ones (their ray count is not known in advance) and
  // sparse-cache lookups.
  void record_path(const CameraSample& cs, RecordedPaths& paths, RayCounts& counts, Batch& batch) const;

  // Light from the important secondary reflectors (4.4): the first bounce, from every visible VPL
  // of `lighting`. `element` picks the systematic subset of VPLs visited (obscurance.vpl_samples).
  Rgb expanded_direct(const IntegratorInputs& lighting, Vec3 p, Vec3 ng, Vec3 ns, Rgb r, uint64_t element,
                      RayCounts& counts) const;

  IntegratorInputs in_;
  std::unique_ptr<Sampler> pixel_sampler_, obscurance_sampler_, inner_sampler_;
  std::unique_ptr<Falloff> falloff_;
  std::unique_ptr<ObscuranceEstimator> estimator_;
  std::unique_ptr<AdaptiveObscuranceEstimator> adaptive_;  // set with obscurance.target_error
};

}  // namespace obscura
