// Sparse obscurances (dissertation 8.3.1, after Christensen's occlusion caching): W is estimated
// at a subset of the primary hits and interpolated between them. Obscurances vary slowly across
// surfaces, so most of an image can be interpolated; where they do not (creases, contact, object
// edges) a geometric error measure refines the sampling.
//
// The subset is a quadtree over the image: cells of `spacing` pixels, whose four corners are
// estimated. A cell is interpolated (bilinearly from its corners) when its corners all hit
// geometry, their normals agree within normal_tolerance, their positions lie within
// distance_tolerance x dmax of each other, and their W differ by at most value_tolerance (the
// last one catches contact shadows on flat floors, which the geometry alone does not see);
// otherwise it is split in four, down to single pixels, which are then all estimated.
//
// The error is measured, not assumed: `validation` interpolated pixels, drawn by a seeded hash,
// are also estimated (with the same element keys as a dense render, so the very values a dense
// image would have), and the RMSE of the interpolation against those estimates, with its standard
// error, is reported. Those pixels then keep their estimates.
#pragma once

#include <cstdint>
#include <vector>

#include "core/progress.h"
#include "obscurance/estimator.h"
#include "render/primary_hits.h"

namespace obscura {

struct SparseSettings {
  uint32_t spacing = 8;             // the coarsest cells, in pixels (a power of two)
  float normal_tolerance = 0.03f;   // 1 - cos of the largest normal angle in an interpolated cell (~14 deg)
  float distance_tolerance = 0.3f;  // largest corner distance in an interpolated cell, as a fraction of dmax
  float value_tolerance = 0.1f;     // largest difference of corner W (any channel) in an interpolated cell
  uint32_t validation = 400;        // interpolated pixels also estimated, to measure the error
  uint64_t seed = 0;                // chooses the validation pixels
  uint32_t threads = 0;             // 0 = all cores
};

struct SparseResult {
  std::vector<Rgb> w;              // per pixel; 0 where no hit
  std::vector<uint8_t> kind;       // 0 no hit, 1 estimated, 2 interpolated, 3 validation (estimated)
  uint64_t estimated = 0;          // pixels estimated for the image (kind 1)
  uint64_t interpolated = 0;       // pixels interpolated (kind 2)
  uint32_t validation = 0;         // pixels estimated to measure the error (kind 3)
  uint64_t rays = 0;               // obscurance rays traced, validation included
  double rmse = 0;                 // RMSE of interpolated W against its estimate (mean over RGB)
  double rmse_stderr = 0;          // its standard error, from the validation sample
};

// `hits` from primary_hits(width, height); pixel i is element i of `estimator` with dimension
// `dim`. Throws InputError for a spacing that is not a power of two, Cancelled on progress->cancel.
SparseResult sparse_obscurance(const std::vector<PrimaryHit>& hits, uint32_t width, uint32_t height,
                               const ObscuranceEstimator& estimator, uint32_t dim, const SparseSettings& settings,
                               Progress* progress);

}  // namespace obscura
