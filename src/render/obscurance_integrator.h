// Ray-traced obscurances (dissertation 6.1, fig. 6.1): at each diffuse hit, direct light by shadow
// rays plus indirect light R(P) * IA * W(P) from Nobs obscurance rays; mirrors and glass are
// followed recursively; obscurance rays meeting them follow 6.2.2 (obscurance/nondiffuse.h), and
// solid translucent materials show inner obscurances (6.2.3). AOVs: final, obscurance, diffuse, direct, indirect, specular.
#pragma once

#include <memory>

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

 private:
  // Light from the important secondary reflectors (4.4): the virtual point lights within dmax.
  Rgb expanded_direct(Vec3 p, Vec3 ng, Vec3 ns, Rgb r, RayCounts& counts) const;

  IntegratorInputs in_;
  std::unique_ptr<Sampler> pixel_sampler_, obscurance_sampler_, inner_sampler_;
  std::unique_ptr<Falloff> falloff_;
  std::unique_ptr<ObscuranceEstimator> estimator_;
  std::unique_ptr<AdaptiveObscuranceEstimator> adaptive_;  // set with obscurance.target_error
};

}  // namespace obscura
