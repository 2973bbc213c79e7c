#include "render/image_tiles.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <mutex>

namespace obscura {

ImageTiles::ImageTiles(const Camera& camera, const RenderSettings& render)
    : render_(render),
      pinhole_(camera, render.width, render.height),
      pixel_sampler_(make_sampler(render.sampler, render.spp, render.seed)),
      tiles_x_((render.width + kTileSize - 1) / kTileSize),
      tiles_y_((render.height + kTileSize - 1) / kTileSize) {}

void ImageTiles::samples(uint32_t tile, std::vector<CameraSample>& out, std::vector<uint32_t>* local_pixel,
                         bool rays) const {
  const uint32_t x0 = (tile % tiles_x_) * kTileSize, y0 = (tile / tiles_x_) * kTileSize;
  const uint32_t x1 = std::min(x0 + kTileSize, render_.width), y1 = std::min(y0 + kTileSize, render_.height);
  const uint32_t tile_width = x1 - x0, tile_pixels = tile_width * (y1 - y0);
  out.clear();
  if (local_pixel) local_pixel->clear();
  // A pixel's jitters as one set: the same points as get_2d per sample, without redoing the
  // per-pixel work (keys, permutation) for every sample.
  std::vector<Vec2> jitter(render_.spp);
  for (uint32_t local = 0; local < tile_pixels; ++local) {
    const uint32_t x = x0 + local % tile_width, y = y0 + local / tile_width;
    const uint64_t pixel = uint64_t(y) * render_.width + x;
    if (rays) pixel_sampler_->get_2d_set(pixel, Dim::PixelFilter, jitter.data());
    for (uint32_t s = 0; s < render_.spp; ++s) {
      out.push_back({rays ? pinhole_.generate(x + jitter[s].x, y + jitter[s].y) : Ray{}, pixel, s});
      if (local_pixel) local_pixel->push_back(local);
    }
  }
}

void ImageTiles::for_each(Progress* progress, const std::function<void(uint32_t tile)>& fn) const {
  tbb::task_arena arena(render_.threads > 0 ? static_cast<int>(render_.threads) : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<uint32_t>(0, count(), 1), [&](const tbb::blocked_range<uint32_t>& r) {
      for (uint32_t t = r.begin(); t != r.end(); ++t) {
        if (progress && progress->cancel.load(std::memory_order_relaxed)) return;
        fn(t);
      }
    });
  });
}

RayCounts ImageTiles::render(Image& image, size_t aov_count, Progress* progress, const Evaluate& evaluate,
                             uint64_t* dropped, bool rays) const {
  if (progress) progress->total = uint64_t(render_.width) * render_.height;
  std::mutex merge;
  RayCounts total_rays;
  uint64_t total_dropped = 0;
  for_each(progress, [&](uint32_t tile) {
    const uint32_t x0 = (tile % tiles_x_) * kTileSize, y0 = (tile / tiles_x_) * kTileSize;
    const uint32_t tile_width = std::min(x0 + kTileSize, render_.width) - x0;
    const uint32_t tile_pixels = tile_width * (std::min(y0 + kTileSize, render_.height) - y0);
    std::vector<CameraSample> all;
    std::vector<uint32_t> local_pixel;
    samples(tile, all, &local_pixel, rays);
    RayCounts rays;
    uint64_t tile_dropped = 0;
    // Per-pixel sums in sample order; Ctrl-C is checked between batches.
    std::vector<Rgb> sum(size_t(tile_pixels) * aov_count, Rgb(0.0f));
    std::vector<uint32_t> kept(tile_pixels, 0);
    std::vector<Rgb> value;
    for (size_t first = 0; first < all.size(); first += kBatchSamples) {
      if (progress && progress->cancel.load(std::memory_order_relaxed)) return;
      const size_t n = std::min(kBatchSamples, all.size() - first);
      value.assign(n * aov_count, Rgb(0.0f));
      evaluate(tile, first, all.data() + first, n, value.data(), rays);
      for (size_t i = 0; i < n; ++i) {
        const Rgb* v = &value[i * aov_count];
        bool finite = true;
        for (size_t a = 0; a < aov_count; ++a) finite = finite && v[a].is_finite();
        if (!finite) {
          ++tile_dropped;
          continue;
        }
        Rgb* s = &sum[size_t(local_pixel[first + i]) * aov_count];
        for (size_t a = 0; a < aov_count; ++a) s[a] += v[a];
        ++kept[local_pixel[first + i]];
      }
    }
    for (uint32_t local = 0; local < tile_pixels; ++local) {
      const uint32_t x = x0 + local % tile_width, y = y0 + local / tile_width;
      const float inv = kept[local] > 0 ? 1.0f / kept[local] : 0.0f;
      for (size_t a = 0; a < aov_count; ++a)
        image.at(static_cast<int>(a), x, y) = sum[size_t(local) * aov_count + a] * inv;
    }
    if (progress) {
      progress->done += tile_pixels;
      progress->rays += rays.total();
    }
    std::lock_guard<std::mutex> lock(merge);
    total_rays += rays;
    total_dropped += tile_dropped;
  });
  if (dropped) *dropped = total_dropped;
  return total_rays;
}

}  // namespace obscura
