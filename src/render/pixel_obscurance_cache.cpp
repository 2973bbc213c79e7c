#include "render/pixel_obscurance_cache.h"

namespace obscura {

PixelObscuranceCache::PixelObscuranceCache(std::vector<SparsePoint> centres, const SparseSettings& settings, float dmax)
    : centres_(std::move(centres)), settings_(settings), dmax_(dmax) {
  w.assign(centres_.size(), Rgb(0.0f));
  kind.assign(centres_.size(), kSparseNone);
  has.assign(centres_.size(), 0);
}

SparsePoint PixelObscuranceCache::point_of(const SurfacePoint& hit) {
  return {hit.position, hit.geometric_normal, hit.shading_normal, hit.object, true};
}

bool PixelObscuranceCache::compatible(uint64_t pixel, const SparsePoint& hit) const {
  return pixel < centres_.size() && sparse_compatible(centres_[pixel], hit, settings_, dmax_);
}

bool PixelObscuranceCache::lookup(uint64_t pixel, const SurfacePoint& hit, Rgb* out) const {
  if (pixel >= has.size() || !has[pixel] || !compatible(pixel, point_of(hit))) return false;
  *out = w[pixel];
  return true;
}

PixelObscuranceCache build_pixel_obscurance_cache(std::vector<SparsePoint> centres, uint32_t width, uint32_t height,
                                                  uint32_t spp, float dmax, const SparseSettings& settings,
                                                  uint64_t seed, uint32_t threads, const FirstHitObscurance& first_hit,
                                                  Progress* progress) {
  PixelObscuranceCache cache(centres, settings, dmax);
  // A pixel's estimate: the mean W of its samples whose first hits may take the cached value,
  // weighted by their share of the pixel's samples.
  const SparseEstimate estimate = [&](const uint32_t* pixels, size_t count, SparseSample* out) {
    std::vector<std::optional<ObscuranceEstimate>> w(count * spp);
    std::vector<SurfacePoint> hits(count * spp);
    first_hit(pixels, count, w.data(), hits.data());
    for (size_t k = 0; k < count; ++k) {
      double sum[3] = {0, 0, 0};
      uint32_t used = 0;
      out[k] = SparseSample{};
      for (uint32_t s = 0; s < spp; ++s) {
        const size_t j = k * spp + s;
        if (!w[j] || !cache.compatible(pixels[k], PixelObscuranceCache::point_of(hits[j]))) continue;
        for (int c = 0; c < 3; ++c) sum[c] += w[j]->w[c];
        out[k].rays += w[j]->traced;
        ++used;
      }
      out[k].weight = float(used) / float(spp);
      if (used) out[k].w = Rgb(float(sum[0] / used), float(sum[1] / used), float(sum[2] / used));
    }
  };
  SparseGridResult grid = sparse_grid(centres, width, height, dmax, settings, seed, threads, estimate, progress);
  cache.w = std::move(grid.w);
  cache.kind = std::move(grid.kind);
  for (size_t i = 0; i < cache.kind.size(); ++i)
    cache.has[i] = cache.kind[i] == kSparseInterpolated || grid.weight[i] > 0;
  cache.stats = grid.stats;
  return cache;
}

}  // namespace obscura
