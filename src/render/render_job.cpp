#include "render/render_job.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <mutex>
#include <vector>

#include "core/error.h"
#include "render/ambient_term.h"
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

namespace {
constexpr uint32_t kTileSize = 16;
// Camera samples per Integrator::trace_many call: at 8 spp x 5 obscurance rays, about 1,000
// obscurance rays per Embree stream.
constexpr size_t kBatchSamples = 128;
}

float default_dmax(const Bounds3& bounds) {
  if (bounds.empty()) return 1.0f;
  const float extent = max_component(bounds.diagonal());
  return extent > 0 ? 0.4f * extent : 1.0f;
}

float default_dmax(const Scene& scene) { return default_dmax(scene.shared_bounds()); }

RenderResult render_image(const RayScene& scene, const Camera& camera, const RenderSettings& render,
                          const ObscuranceSettings& obscurance, Progress* progress) {
  validate(render);
  validate(obscurance);
  const auto start = std::chrono::steady_clock::now();
  const LightSet lights(scene);
  RenderResult result;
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

  const uint32_t tiles_x = (render.width + kTileSize - 1) / kTileSize;
  const uint32_t tiles_y = (render.height + kTileSize - 1) / kTileSize;
  if (progress) progress->total = uint64_t(render.width) * render.height;
  std::mutex merge;
  RayCounts total_rays;
  uint64_t dropped = 0;

  auto render_tile = [&](uint32_t tile) {
    if (progress && progress->cancel.load(std::memory_order_relaxed)) return;
    const uint32_t x0 = (tile % tiles_x) * kTileSize, y0 = (tile / tiles_x) * kTileSize;
    const uint32_t x1 = std::min(x0 + kTileSize, render.width), y1 = std::min(y0 + kTileSize, render.height);
    const uint32_t tile_width = x1 - x0, tile_pixels = tile_width * (y1 - y0);
    RayCounts rays;
    uint64_t tile_dropped = 0;
    // The tile's samples, pixel by pixel in sample order, traced in batches of kBatchSamples (one
    // call, so the integrator can share work across them); a batch depends only on the tile, never
    // on threads. Per-pixel sums in sample order; Ctrl-C is checked between batches.
    std::vector<Rgb> sum(size_t(tile_pixels) * aov_count, Rgb(0.0f));
    std::vector<uint32_t> kept(tile_pixels, 0);
    std::vector<CameraSample> batch;
    std::vector<uint32_t> batch_pixel;  // tile-local pixel of each sample
    std::vector<Rgb> value;
    auto flush = [&] {
      value.assign(batch.size() * aov_count, Rgb(0.0f));
      integrator->trace_many(batch.data(), batch.size(), value.data(), rays);
      for (size_t i = 0; i < batch.size(); ++i) {
        const Rgb* v = &value[i * aov_count];
        bool finite = true;
        for (size_t a = 0; a < aov_count; ++a) finite = finite && v[a].is_finite();
        if (!finite) {
          ++tile_dropped;
          continue;
        }
        Rgb* s = &sum[size_t(batch_pixel[i]) * aov_count];
        for (size_t a = 0; a < aov_count; ++a) s[a] += v[a];
        ++kept[batch_pixel[i]];
      }
      batch.clear();
      batch_pixel.clear();
    };
    // A pixel's jitters as one set: the same points as camera_ray's, without redoing the
    // per-pixel work (keys, permutation) for every sample.
    std::vector<Vec2> jitter(render.spp);
    for (uint32_t local = 0; local < tile_pixels; ++local) {
      const uint32_t x = x0 + local % tile_width, y = y0 + local / tile_width;
      const uint64_t pixel = uint64_t(y) * render.width + x;
      pixel_sampler->get_2d_set(pixel, Dim::PixelFilter, jitter.data());
      for (uint32_t s = 0; s < render.spp; ++s) {
        batch.push_back({pinhole.generate(x + jitter[s].x, y + jitter[s].y), pixel, s});
        batch_pixel.push_back(local);
        if (batch.size() == kBatchSamples) {
          if (progress && progress->cancel.load(std::memory_order_relaxed)) return;
          flush();
        }
      }
    }
    if (progress && progress->cancel.load(std::memory_order_relaxed)) return;
    if (!batch.empty()) flush();
    for (uint32_t local = 0; local < tile_pixels; ++local) {
      const uint32_t x = x0 + local % tile_width, y = y0 + local / tile_width;
      const float inv = kept[local] > 0 ? 1.0f / kept[local] : 0.0f;
      for (size_t a = 0; a < aov_count; ++a)
        result.image.at(static_cast<int>(a), x, y) = sum[size_t(local) * aov_count + a] * inv;
    }
    if (progress) {
      progress->done += tile_pixels;
      progress->rays += rays.total();
    }
    std::lock_guard<std::mutex> lock(merge);
    total_rays += rays;
    dropped += tile_dropped;
  };

  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<uint32_t>(0, tiles_x * tiles_y, 1), [&](const tbb::blocked_range<uint32_t>& r) {
      for (uint32_t t = r.begin(); t != r.end(); ++t) render_tile(t);
    });
  });
  if (progress && progress->cancel) throw Cancelled();
  result.rays = total_rays;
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
