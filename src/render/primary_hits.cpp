#include "render/primary_hits.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "render/pinhole_camera.h"

namespace obscura {

std::vector<PrimaryHit> primary_hits(const RayScene& scene, const Camera& camera, uint32_t width, uint32_t height) {
  const PinholeCamera pinhole(camera, width, height);
  std::vector<PrimaryHit> hits(size_t{width} * height);
  // Rows in parallel on the calling arena; each pixel is written once, so the order does not matter.
  tbb::parallel_for(tbb::blocked_range<uint32_t>(0, height, 4), [&](const tbb::blocked_range<uint32_t>& rows) {
    for (uint32_t y = rows.begin(); y != rows.end(); ++y)
      for (uint32_t x = 0; x < width; ++x) {
        const Ray ray = pinhole.generate(x + 0.5f, y + 0.5f);
        Hit hit;
        if (!scene.intersect(ray, &hit)) continue;
        const SurfacePoint sp = scene.surface(ray, hit);
        hits[size_t{y} * width + x] = {sp.position, sp.geometric_normal, sp.shading_normal, sp.object, true};
      }
  });
  return hits;
}

}  // namespace obscura
