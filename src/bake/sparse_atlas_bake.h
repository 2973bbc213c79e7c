// Sparse lightmap bakes (8.3.1, `bake --target atlas --sparse`): the quadtree of
// obscurance/sparse_grid.h over the atlas's texel grid. A texel's group is its chart, so texels
// that neighbour each other in the atlas but not on the surface are never interpolated together,
// and empty texels (between charts) and texels inside geometry (the validity probe, run first on
// every texel exactly as a dense bake runs it) are no corners and take no interpolated value.
// Estimated texels get the very W a dense bake gives them (same element index, same rays), so the
// validation texels measure the interpolation's error against the dense bake.
//
// No checkpoints: the quadtree is one pass over the whole atlas, refined level by level.
#pragma once

#include "bake/bake_job.h"
#include "bake/baker.h"
#include "obscurance/sparse_grid.h"

namespace obscura {

struct SparseBakeResult {
  BakeRunStats run;
  SparseStats sparse;
  std::vector<uint8_t> kind;  // SparseKind per element (0: unusable or inside geometry)
  uint64_t probe_rays = 0;    // of run.rays, the validity probe's (the same as a dense bake's)
};

// Fills `values` (resized here) for the atlas elements of `baker`; interpolated texels cast only
// the probe's rays and get the measured interpolation RMSE as their standard error. `seed` chooses
// the validation texels; the result does not depend on `threads`. Throws Cancelled on
// progress->cancel (nothing kept).
SparseBakeResult run_sparse_atlas_bake(const Baker& baker, const BakeElements& elements, const SparseSettings& settings,
                                       uint64_t seed, uint32_t threads, BakeValues& values, Progress* progress);

}  // namespace obscura
