// A whole bake as `obscura bake` runs it, so the command only parses, calls and prints: the
// defaults a bake takes from its scene, the elements, the estimation (dense in checkpointed
// chunks, or the sparse atlas quadtree), the lightmap, and the figures the summary reports.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>

#include "accel/ray_scene.h"
#include "bake/bake_elements.h"
#include "bake/bake_job.h"
#include "bake/bake_settings.h"
#include "bake/baker.h"
#include "core/progress.h"
#include "image/image.h"
#include "obscurance/sparse_grid.h"
#include "render/settings.h"

namespace obscura {

// The bake default sampler (kDefaultBakeSampler) unless the scene's render settings name one;
// command-line options go on top of this.
void use_bake_sampler_default(const Scene& scene, RenderSettings& render);

// Fills what the settings leave to the scene: the patch size (default_patch_size()) and, for an
// atlas given neither size nor density, kDefaultAtlasResolution.
void resolve_bake_defaults(const Scene& scene, BakeSettings& bake);

struct BakeRequest {
  BakeSettings bake;               // defaults already resolved (resolve_bake_defaults)
  ObscuranceSettings obscurance;
  RenderSettings render;           // the sampler, seed and threads
  BakeJobOptions job;              // checkpoint and resume; threads and fingerprint are filled in
};

// Rays per element, all kinds (W, plus the AO and the atlas probe when they are on).
struct RayQuantiles {
  double mean = 0;
  uint32_t p10 = 0, p50 = 0, p90 = 0, max = 0;
};
RayQuantiles ray_quantiles(std::vector<uint32_t> rays);

struct BakeResult {
  BakeElements elements;
  BakeValues values;
  BakeRunStats stats;
  float dmax = 0;
  AmbientTerm ambient;             // Rave and IA of the bake
  nlohmann::json ambient_field;    // --ambient lightshot/local: the measured field's figures, else null
  nlohmann::json settings;         // every setting that changes a value (fingerprinted, summarised)
  size_t invalid = 0;              // elements inside geometry (atlas: not counting unusable texels)
  std::optional<Image> lightmap;   // atlas bakes: lightmap_image(), with a "sparse" layer when sparse
  std::optional<RayQuantiles> adaptive;  // with a target error
  // With --sparse: the quadtree's figures, and the rays a dense bake of the same atlas casts (the
  // same probe, and `rays` for W at every usable texel: an upper bound, as the estimator skips
  // directions below the surface).
  std::optional<SparseStats> sparse;
  uint64_t sparse_dense_rays = 0;
};

// Runs the bake of `elements` (make_bake_elements() of the same scene and settings) on `scene`.
// Throws InputError for settings out of range, Cancelled on progress->cancel (after saving the
// checkpoint, when one is set).
BakeResult bake_scene(const RayScene& scene, const BakeRequest& request, BakeElements elements, Progress* progress);

}  // namespace obscura
