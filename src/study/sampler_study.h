// The sampler comparison of the dissertation's section 4.5 (fig. 4.5-4.8): obscurance-only images
// of one view, for every sampler and sample count, averaged over runs with different seeds, against
// a high-sample reference. Only the hemisphere sampler varies: one camera ray per pixel through
// its centre, the same primary hits for every image.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "accel/ray_scene.h"
#include "core/progress.h"
#include "core/rgb.h"
#include "render/settings.h"
#include "scene/camera.h"

namespace obscura {

struct SamplerStudySettings {
  std::vector<std::string> samplers;                    // empty: every registered sampler
  std::vector<uint32_t> sample_counts{4, 9, 16, 25, 36};  // obscurance rays per hit (fig. 4.5)
  uint32_t runs = 10;                                   // images per (sampler, count), seeds seed+0..
  uint32_t width = 160, height = 120;
  uint64_t seed = 0;
  uint32_t threads = 0;                                 // 0 = all cores
  uint32_t reference_rays = 4096;                       // stratified rays per hit of the reference
};

// One (sampler, sample count) cell of the study.
struct SamplerStudyCell {
  std::string sampler;
  uint32_t samples = 0;
  double mse = 0;             // mean over runs of the image MSE (mean over hit pixels and RGB)
  double mse_stderr = 0;      // standard error of that mean (spread over the runs)
  double seconds = 0;         // median CPU time per image (all threads, obscurance rays only): on a
                              // shared machine CPU time barely moves with load, wall time does
  double wall_seconds = 0;    // median wall time per image
  double rays = 0;            // mean rays traced per image
  std::vector<float> mse_map; // per pixel, mean over runs of the squared error (0 where no hit)
  double efficiency() const { return 1.0 / (mse * seconds); }
};

struct SamplerStudyResult {
  uint32_t width = 0, height = 0;
  uint64_t hit_pixels = 0;
  std::vector<bool> hit;            // per pixel: the camera ray met geometry
  std::vector<Rgb> reference;       // W per pixel (0 where no hit)
  std::vector<float> ray_variance;  // per pixel, variance of one ray's value (mean over RGB), fig. 4.8
  double reference_mse = 0;         // the reference's own estimated MSE: a floor under every cell's MSE
  double reference_seconds = 0;
  bool reference_cached = false;    // read from the cache instead of computed
  std::filesystem::path reference_path;
  std::vector<SamplerStudyCell> cells;  // samplers in order, then counts in order

  const SamplerStudyCell* find(const std::string& sampler, uint32_t samples) const;
};

// Runs the study. The reference is cached in `cache_dir` (created if needed) under a name keyed by
// the scene, camera and every setting it depends on, so a rerun skips it. `progress` may be null;
// if its cancel flag is set the study throws Cancelled.
SamplerStudyResult run_sampler_study(const RayScene& scene, const Camera& camera, const SamplerStudySettings& study,
                                     const ObscuranceSettings& obscurance, const std::filesystem::path& cache_dir,
                                     Progress* progress);

// Validates the settings (counts > 0, runs >= 2, known samplers, size); throws InputError.
void validate(const SamplerStudySettings& s);

}  // namespace obscura
