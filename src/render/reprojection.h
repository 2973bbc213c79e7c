// Reprojection between the eyes of a camera animation (dissertation 7.1): where a world point
// lands in another frame's pinhole image, and whether that frame's eye sees it. The inverse of
// PinholeCamera::generate, so a hit found through pixel (x, y) projects back to (x, y).
#pragma once

#include <cstdint>
#include <optional>

#include "accel/ray_scene.h"
#include "core/vec.h"
#include "render/pinhole_camera.h"
#include "scene/camera.h"

namespace obscura {

class CameraProjection {
 public:
  CameraProjection(const Camera& camera, uint32_t width, uint32_t height);

  // Continuous pixel coordinates of `p` from the image's top-left corner (the `x`, `y` that
  // PinholeCamera::generate takes), or nullopt when `p` is not in front of the eye.
  std::optional<Vec2> project(Vec3 p) const;
  // The index y * width + x of the pixel `p` lands in, or nullopt when it is behind the eye or
  // outside the image.
  std::optional<uint32_t> pixel_of(Vec3 p) const;

  Vec3 eye() const { return eye_; }
  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }

 private:
  Vec3 eye_, forward_, right_, down_;  // right_ and down_ as in PinholeCamera: one pixel long
  float inv_right2_, inv_down2_;       // 1 / |right_|^2, 1 / |down_|^2
  uint32_t width_, height_;
};

// Whether the eye at `eye` sees the surface point `p` whose geometric normal `ng` faces the eye
// that found it: `eye` on the same side of the surface, and one shadow ray from `p` (offset as
// every ray leaving a surface is, spawn_ray_to) reaching it unblocked.
bool eye_sees(const RayScene& scene, Vec3 p, Vec3 ng, Vec3 eye);

// The pixel of `to` that a hit (`p`, `ng` facing the eye that found it) is reprojected to: in
// front of the eye, inside the image and visible (eye_sees), else nullopt. `shadow_rays` counts
// the visibility rays traced (0 or 1).
std::optional<uint32_t> reproject(const RayScene& scene, const CameraProjection& to, Vec3 p, Vec3 ng,
                                  uint64_t& shadow_rays);

}  // namespace obscura
