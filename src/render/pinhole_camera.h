// Primary rays of a pinhole camera.
#pragma once

#include <cmath>

#include "accel/ray.h"
#include "scene/camera.h"

namespace obscura {

class PinholeCamera {
 public:
  PinholeCamera(const Camera& camera, uint32_t width, uint32_t height) : origin_(camera.position) {
    const Vec3 forward = normalize(camera.look_at - camera.position);
    const Vec3 right = normalize(cross(forward, camera.up));
    const Vec3 up = cross(right, forward);
    // The field of view spans the shorter image side.
    const float half = std::tan(camera.fov_degrees * 0.5f * 3.14159265358979f / 180.0f);
    const float shorter = static_cast<float>(std::min(width, height));
    const float scale = 2.0f * half / shorter;
    right_ = right * scale;
    down_ = -up * scale;
    corner_ = forward - right_ * (width * 0.5f) - down_ * (height * 0.5f);
  }
  // `x`, `y` in pixels from the top-left corner of the image (continuous).
  Ray generate(float x, float y) const { return Ray{origin_, normalize(corner_ + right_ * x + down_ * y)}; }
  // The image plane at unit distance: direction to the top-left corner, and one pixel right and down
  // (for reprojection, render/reprojection.h).
  Vec3 corner() const { return corner_; }
  Vec3 right() const { return right_; }
  Vec3 down() const { return down_; }

 private:
  Vec3 origin_, corner_, right_, down_;
};

}  // namespace obscura
