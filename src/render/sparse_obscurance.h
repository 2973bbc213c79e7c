// Sparse obscurances of an image's pixel-centre hits (obscurance/sparse_grid.h on the image),
// for `obscura study sparse`: each estimated pixel takes one estimate at its centre hit, with
// pixel i as element i of the estimator, so a dense pass (spacing 1, no validation) gives the
// very values the sparse one interpolates between. `render --sparse` caches W per pixel instead
// (render/pixel_obscurance_cache.h).
#pragma once

#include <cstdint>
#include <vector>

#include "core/progress.h"
#include "obscurance/estimator.h"
#include "obscurance/sparse_grid.h"
#include "render/primary_hits.h"

namespace obscura {

// The hits as grid points: one group per object.
std::vector<SparsePoint> sparse_points(const std::vector<PrimaryHit>& hits);

// `hits` from primary_hits(width, height); pixel i is element i of `estimator` with dimension
// `dim`; `seed` chooses the validation pixels, `threads` 0 = all cores. Throws InputError for bad
// settings, Cancelled on progress->cancel.
SparseGridResult sparse_obscurance(const std::vector<PrimaryHit>& hits, uint32_t width, uint32_t height,
                                   const ObscuranceEstimator& estimator, uint32_t dim, const SparseSettings& settings,
                                   uint64_t seed, uint32_t threads, Progress* progress);

}  // namespace obscura
