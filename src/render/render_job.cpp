#include "render/render_job.h"

#include <tbb/task_arena.h>

#include <chrono>
#include <vector>

#include "core/error.h"
#include "render/ambient_term.h"
#include "render/image_tiles.h"
#include "render/integrator.h"
#include "render/light_set.h"
#include "render/obscurance_integrator.h"
#include "render/pinhole_camera.h"
#include "render/pixel_obscurance_cache.h"
#include "render/primary_hits.h"
#include "render/sparse_obscurance.h"
#include "sampling/hash.h"
#include "sampling/sampler.h"

namespace obscura {

float default_dmax(const Bounds3& bounds) {
  if (bounds.empty()) return 1.0f;
  const float extent = max_component(bounds.diagonal());
  return extent > 0 ? 0.4f * extent : 1.0f;
}

float default_dmax(const Scene& scene) { return default_dmax(scene.shared_bounds()); }

IntegratorInputs resolve_integrator_inputs(const RayScene& scene, const LightSet& lights, const RenderSettings& render,
                                           const ObscuranceSettings& obscurance, RenderResult& result) {
  const auto start = std::chrono::steady_clock::now();
  // Only the obscurance integrator multiplies by IA: the path tracer and AO skip the light shooting.
  AmbientTerm ambient = render.integrator == "obscurance"
                            ? resolve_ambient(scene, obscurance, render.seed, &result.lightshot, &result.ambient_field)
                            : resolve_ambient(scene.scene(), obscurance);
  result.ambient_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const bool vpls = obscurance.expand_direct && result.lightshot && !result.lightshot->vpls.empty();
  if (vpls) ambient.ambient_intensity = ambient_beside_vpls(ambient);
  result.ambient_source = ambient.source;
  result.average_reflectivity = ambient.average_reflectivity;
  result.ambient_intensity = ambient.ambient_intensity;
  IntegratorInputs inputs{scene,
                          lights,
                          render,
                          obscurance,
                          obscurance.dmax ? *obscurance.dmax : default_dmax(scene.scene()),
                          ambient.average_reflectivity,
                          ambient.ambient_intensity,
                          vpls ? &result.lightshot->vpls : nullptr};
  if (ambient.source == AmbientSource::kLocal) inputs.ambient_field = result.ambient_field.get();
  // A light-shot Rave changes with every move of a light. In an animation W's escaped rays take
  // the analytic Rave instead (eq. 4.2, the area-weighted reflectivity, which lights do not
  // change), so that W, which a light animation records once (7.3), is the same in every frame
  // and `render --frame N` equals that frame of `animate`. IA keeps the frame's light-shot value.
  if (scene.scene().animation && obscurance.color_bleeding && result.lightshot && !obscurance.average_reflectivity)
    inputs.open_reflectivity = resolve_ambient(scene.scene(), obscurance).average_reflectivity;
  return inputs;
}

RenderResult render_image(const RayScene& scene, const Camera& camera, const RenderSettings& render,
                          const ObscuranceSettings& obscurance, Progress* progress) {
  validate(render);
  validate(obscurance);
  const auto start = std::chrono::steady_clock::now();
  const LightSet lights(scene);
  RenderResult result;
  IntegratorInputs inputs = resolve_integrator_inputs(scene, lights, render, obscurance, result);
  const auto pixel_sampler = make_sampler(render.sampler, render.spp, render.seed);
  const PinholeCamera pinhole(camera, render.width, render.height);
  auto camera_ray = [&](uint64_t pixel, uint32_t s) {
    const Vec2 jitter = pixel_sampler->get_2d(pixel, s, Dim::PixelFilter);
    return pinhole.generate(uint32_t(pixel % render.width) + jitter.x, uint32_t(pixel / render.width) + jitter.y);
  };
  tbb::task_arena arena(render.threads > 0 ? static_cast<int>(render.threads) : tbb::task_arena::automatic);
  std::optional<PixelObscuranceCache> cache;
  if (obscurance.sparse) {
    if (render.integrator != "obscurance")
      throw InputError("", "--sparse", "sparse sampling is for the obscurance integrator, not " + render.integrator);
    const auto cache_start = std::chrono::steady_clock::now();
    const ObscuranceIntegrator dense(inputs);  // the integrator's own estimates, before the cache exists
    const FirstHitObscurance first_hit = [&](const uint32_t* pixels, size_t count,
                                             std::optional<ObscuranceEstimate>* out, SurfacePoint* hits) {
      std::vector<CameraSample> samples;
      samples.reserve(count * render.spp);
      for (size_t k = 0; k < count; ++k)
        for (uint32_t s = 0; s < render.spp; ++s) samples.push_back({camera_ray(pixels[k], s), pixels[k], s});
      dense.first_hit_obscurance(samples.data(), samples.size(), out, hits);
    };
    std::vector<PrimaryHit> centres;
    arena.execute([&] { centres = primary_hits(scene, camera, render.width, render.height); });
    cache = build_pixel_obscurance_cache(sparse_points(centres), render.width, render.height, render.spp, inputs.dmax,
                                         *obscurance.sparse, render.seed, render.threads, first_hit, progress);
    inputs.sparse = &*cache;
    result.sparse = cache->stats;
    result.sparse_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - cache_start).count();
    if (progress) progress->done = 0;
  }
  const auto integrator = make_integrator(render.integrator, inputs);

  result.image = Image(static_cast<int>(render.width), static_cast<int>(render.height));
  const std::vector<std::string> aov_names = integrator->aov_names();
  for (const std::string& name : aov_names) result.image.add_layer(name);
  const size_t aov_count = aov_names.size();
  if (cache) {  // after the integrator's AOVs: which pixels the sparse pass estimated (1, 3) or interpolated (2)
    ImageLayer& kind = result.image.add_layer("sparse");
    for (size_t i = 0; i < kind.pixels.size(); ++i) kind.pixels[i] = Rgb(float(cache->kind[i]));
  }

  const ImageTiles tiles(camera, render);
  uint64_t dropped = 0;
  const RayCounts rays =
      tiles.render(result.image, aov_count, progress,
                   [&](uint32_t, size_t, const CameraSample* samples, size_t count, Rgb* values, RayCounts& counts) {
                     integrator->trace_many(samples, count, values, counts);
                   },
                   &dropped);
  if (progress && progress->cancel) throw Cancelled();
  result.rays = rays;
  if (result.sparse) {  // the cache pass: its obscurance rays, its centre rays and its pixels' sample rays
    result.rays.obscurance += result.sparse->rays;
    result.rays.camera += uint64_t(render.width) * render.height +
                          uint64_t(render.spp) * (result.sparse->estimated + result.sparse->validation);
  }
  result.dropped_samples = dropped;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace obscura
