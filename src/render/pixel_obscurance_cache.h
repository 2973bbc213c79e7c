// W per pixel for `render --sparse` (8.3.1): the obscurance of the surface seen through each
// pixel, estimated at a quadtree of pixels and interpolated between them (obscurance/sparse_grid.h),
// then looked up by the obscurance integrator at first hits instead of estimated.
//
// A pixel's value belongs to its centre hit (the camera ray through the pixel centre). A first hit
// of one of the pixel's jittered samples takes it only when it is compatible with that centre hit
// (same object, normals and distance within the sparse tolerances); other samples (silhouettes,
// thin objects) estimate their own W as a dense render does. An estimated pixel's value is the
// mean of the W that the dense render estimates at its compatible samples (same rays: the
// integrator's own estimate), so there its obscurance AOV equals the dense one; an interpolated
// pixel's error against the dense render is (compatible samples / spp) x (interpolated - that
// mean), which the validation pixels measure.
//
// The cache keeps per-pixel surfaces and W apart from the lighting, so another pass over the same
// pixels (a camera that does not move, a relit frame) can reuse it.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "accel/ray.h"
#include "core/progress.h"
#include "obscurance/estimator.h"
#include "obscurance/sparse_grid.h"

namespace obscura {

class PixelObscuranceCache {
 public:
  PixelObscuranceCache(std::vector<SparsePoint> centres, const SparseSettings& settings, float dmax);

  // The surface `hit` as a grid point (its object is its group).
  static SparsePoint point_of(const SurfacePoint& hit);
  // Whether `hit` (a first hit of one of the pixel's samples) may take the pixel's value.
  bool compatible(uint64_t pixel, const SparsePoint& hit) const;
  // The pixel's W for `hit`, or false where it has none or `hit` is not compatible.
  bool lookup(uint64_t pixel, const SurfacePoint& hit, Rgb* w) const;

  // Filled by build_pixel_obscurance_cache.
  std::vector<Rgb> w;          // per pixel
  std::vector<uint8_t> kind;   // SparseKind per pixel
  std::vector<uint8_t> has;    // 1: w is usable (estimated with weight > 0, or interpolated)
  SparseStats stats;

 private:
  std::vector<SparsePoint> centres_;
  SparseSettings settings_;
  float dmax_;
};

// For pixels `pixels[0 .. count)`, the W at the first hit of each of their spp samples (sample s
// of pixel k in out[k * spp + s]), estimated exactly as the integrator's trace() does, with those
// hits in `hits` (same layout); nullopt where trace() estimates no first-hit W (a miss, a black
// diffuse lobe, the back of a one-sided material). A batch, so that its rays can be traced as one
// stream. Called from several threads at once.
using FirstHitObscurance = std::function<void(const uint32_t* pixels, size_t count,
                                              std::optional<ObscuranceEstimate>* out, SurfacePoint* hits)>;

// Runs the quadtree over `centres` (width x height, from primary_hits) with `spp` samples per
// pixel. `seed` chooses the validation pixels; the result does not depend on `threads`.
PixelObscuranceCache build_pixel_obscurance_cache(std::vector<SparsePoint> centres, uint32_t width, uint32_t height,
                                                  uint32_t spp, float dmax, const SparseSettings& settings,
                                                  uint64_t seed, uint32_t threads, const FirstHitObscurance& first_hit,
                                                  Progress* progress);

}  // namespace obscura
