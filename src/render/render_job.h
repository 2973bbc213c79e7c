// Orchestrates one render: resolves the ambient term and dmax, splits the image into tiles, runs
// them on the thread pool, reports progress, and gathers AOVs and ray counts. Pixel values depend
// only on (seed, pixel, sample index), never on the thread count or tile order.
#pragma once

#include <optional>

#include "accel/ray_scene.h"
#include "core/progress.h"
#include "image/image.h"
#include "obscurance/ambient.h"
#include "render/ambient_term.h"
#include "render/integrator.h"
#include "render/light_shooting.h"
#include "render/ray_counts.h"
#include "render/settings.h"

namespace obscura {

struct RenderResult {
  Image image;  // one layer per AOV, "final" first
  RayCounts rays;
  double seconds = 0;
  uint64_t dropped_samples = 0;  // samples whose value was NaN or infinite, left out of the average
  Rgb average_reflectivity, ambient_intensity;  // the ambient term used
  std::optional<LightShotAmbient> lightshot;    // when light shooting ran (--ambient lightshot/local, --expand-direct)
  std::shared_ptr<const AmbientField> ambient_field;  // --ambient lightshot/local: the measured IA
  AmbientSource ambient_source = AmbientSource::kAnalytic;
  double ambient_seconds = 0;  // of `seconds`, light shooting and the ambient field
  // --sparse: the cache pass (its rays are also in `rays.obscurance`) and its measured error.
  std::optional<SparseStats> sparse;
  double sparse_seconds = 0;  // of `seconds`, the cache pass
};

// dmax used when the user gives none: 0.4 of the scene's largest extent (the dissertation finds a
// quarter to a half of the scene's size best, 4.3).
float default_dmax(const Bounds3& bounds);
// The same for a scene, from its shared bounds: for an animation, the union over every frame, so
// dmax does not change when an object moves outward (Scene::shared_bounds).
float default_dmax(const Scene& scene);

// What render_image resolves before it traces: the ambient term (light shooting included, its
// tallies, field and seconds into `result`) and dmax, as the integrator's inputs, which point into
// `result` and `lights` (both must outlive them).
IntegratorInputs resolve_integrator_inputs(const RayScene& scene, const LightSet& lights, const RenderSettings& render,
                                           const ObscuranceSettings& obscurance, RenderResult& result);

// Renders `scene` from `camera`. `progress` may be null; if its cancel flag is set the job stops
// and throws Cancelled. With obscurance.sparse a cache pass over the pixel-centre hits comes
// first (render/pixel_obscurance_cache.h); InputError unless the integrator is "obscurance".
RenderResult render_image(const RayScene& scene, const Camera& camera, const RenderSettings& render,
                          const ObscuranceSettings& obscurance, Progress* progress);

}  // namespace obscura
