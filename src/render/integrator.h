// Per-sample tracers, registered by name. Threading, tiling and progress live in render_job; an
// integrator only answers "what does this camera ray see", per AOV.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "accel/ray_scene.h"
#include "render/ambient_field.h"
#include "render/light_set.h"
#include "render/light_shooting.h"
#include "render/ray_counts.h"
#include "render/settings.h"

namespace obscura {

class PixelObscuranceCache;

// Everything an integrator needs, resolved once per render (dmax and the ambient term included).
struct IntegratorInputs {
  const RayScene& scene;
  const LightSet& lights;
  RenderSettings render;
  ObscuranceSettings obscurance;
  float dmax;                  // resolved: given, or from the scene's bounds
  Rgb average_reflectivity;    // Rave, computed or given
  Rgb ambient_intensity;       // IA, computed or given
  const std::vector<VirtualPointLight>* vpls = nullptr;  // --expand-direct (4.4), else null
  const PixelObscuranceCache* sparse = nullptr;           // --sparse (8.3.1): first-hit W per pixel, else null
  const AmbientField* ambient_field = nullptr;            // --ambient local (8.3.2): IA per point, else null
  // What W's rays that escape count with colour bleeding, where it is not Rave: in an animation
  // with light-shot Rave, the analytic Rave (render_job), so W holds still while lights move.
  std::optional<Rgb> open_reflectivity;
  Rgb w_open_reflectivity() const { return open_reflectivity.value_or(average_reflectivity); }
  // IA at a point facing `n`: the field's where there is one, else ambient_intensity.
  Rgb ambient_at(Vec3 p, Vec3 n) const { return ambient_field ? ambient_field->at(p, n) : ambient_intensity; }
};

// One camera ray: the pixel and sample index seed every decision along its path.
struct CameraSample {
  Ray ray;
  uint64_t pixel = 0;
  uint32_t sample = 0;
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  // Output layers; the first is the final image.
  virtual std::vector<std::string> aov_names() const = 0;
  // Adds this sample's value of every AOV to `aovs` (one Rgb per name, same order).
  virtual void trace(const Ray& camera_ray, uint64_t pixel, uint32_t sample, Rgb* aovs, RayCounts& counts) const = 0;
  // trace() for `count` samples, sample i adding to aovs[i * aov_names().size() ...] (zeroed by
  // the caller). Integrators that gain from working across samples (obscurance estimates traced
  // as one ray stream) override it; each sample's values never depend on the others in the batch.
  virtual void trace_many(const CameraSample* samples, size_t count, Rgb* aovs, RayCounts& counts) const;
};

// "obscurance" (ray-traced obscurances, ch. 6.1), "pathtrace" (reference), "ao" (pbrt-v4's
// ambientocclusion). Throws InputError for other names.
std::unique_ptr<Integrator> make_integrator(const std::string& name, const IntegratorInputs& inputs);
std::vector<std::string> integrator_names();
// The AOVs an integrator writes, known before anything is built (so options can be checked early).
std::vector<std::string> integrator_aov_names(const std::string& name);
// Whether the kind casts `obscurance.rays` rays per hit or sample (obscurance, ao; not the path
// tracer), so a summary states that count only where it means something.
bool integrator_casts_obscurance_rays(const std::string& name);

}  // namespace obscura
