// How a render walks its image: 16x16 tiles on the thread pool, each tile's camera samples pixel
// by pixel in sample order, traced in batches. Pixel values depend only on (seed, pixel, sample
// index), never on the thread count or the tile order. render_image and the light-animation reuse
// (render/light_animation_reuse.h) walk it the same way, so the same sample meets the same batch.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "core/progress.h"
#include "image/image.h"
#include "render/integrator.h"
#include "render/pinhole_camera.h"
#include "render/ray_counts.h"
#include "render/settings.h"
#include "sampling/sampler.h"

namespace obscura {

class ImageTiles {
 public:
  static constexpr uint32_t kTileSize = 16;
  // Camera samples per evaluation: at 8 spp x 5 obscurance rays, about 1,000 obscurance rays per
  // Embree stream.
  static constexpr size_t kBatchSamples = 128;

  ImageTiles(const Camera& camera, const RenderSettings& render);
  uint32_t count() const { return tiles_x_ * tiles_y_; }
  // The tile's camera samples (jittered as render's pixel sampler says), pixel by pixel in sample
  // order; `local_pixel` (optional) gets each sample's pixel within the tile. Without `rays` only
  // the pixel and sample indices are set (for shading recorded paths).
  void samples(uint32_t tile, std::vector<CameraSample>& out, std::vector<uint32_t>* local_pixel = nullptr,
               bool rays = true) const;

  // fn(tile) for every tile, on render.threads threads (0: all cores); stops starting tiles once
  // progress->cancel is set.
  void for_each(Progress* progress, const std::function<void(uint32_t tile)>& fn) const;

  // Values of samples [first, first + count) of `tile` (the order of samples()): one Rgb per AOV
  // each, added to the zeroed `values`.
  using Evaluate = std::function<void(uint32_t tile, size_t first, const CameraSample* samples, size_t count,
                                      Rgb* values, RayCounts& rays)>;
  // Every tile evaluated in batches of kBatchSamples; per pixel the mean of its finite samples
  // (a sample with any NaN or infinite AOV is dropped) into image layers [0, aov_count), which
  // must exist. Progress counts pixels. Returns the rays; `dropped` gets the dropped samples.
  RayCounts render(Image& image, size_t aov_count, Progress* progress, const Evaluate& evaluate,
                   uint64_t* dropped, bool rays = true) const;

 private:
  RenderSettings render_;
  PinholeCamera pinhole_;
  std::unique_ptr<Sampler> pixel_sampler_;
  uint32_t tiles_x_, tiles_y_;
};

}  // namespace obscura
