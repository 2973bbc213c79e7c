// The surface seen through each pixel centre: one camera ray per pixel, for image-space
// experiments on the obscurance alone (the sampler study, sparse sampling).
#pragma once

#include <cstdint>
#include <vector>

#include "accel/ray_scene.h"
#include "scene/camera.h"

namespace obscura {

struct PrimaryHit {
  Vec3 p, ng, ns;  // position and normals on the side the camera sees
  uint32_t object = 0;
  bool valid = false;  // false where the ray meets nothing
};

// Row-major, width * height entries; rows traced in parallel on the calling task arena.
std::vector<PrimaryHit> primary_hits(const RayScene& scene, const Camera& camera, uint32_t width, uint32_t height);

}  // namespace obscura
