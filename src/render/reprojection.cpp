#include "render/reprojection.h"

#include <algorithm>
#include <cmath>

namespace obscura {

CameraProjection::CameraProjection(const Camera& camera, uint32_t width, uint32_t height)
    : eye_(camera.position), width_(width), height_(height) {
  // The same basis as PinholeCamera's, so the two are exact inverses up to rounding.
  const PinholeCamera pinhole(camera, width, height);
  right_ = pinhole.right();
  down_ = pinhole.down();
  forward_ = pinhole.corner() + right_ * (width * 0.5f) + down_ * (height * 0.5f);  // unit, the view axis
  inv_right2_ = 1.0f / dot(right_, right_);
  inv_down2_ = 1.0f / dot(down_, down_);
}

std::optional<Vec2> CameraProjection::project(Vec3 p) const {
  // generate(x, y) points along forward + right (x - w/2) + down (y - h/2), the three mutually
  // orthogonal: scale d = p - eye to unit depth along forward, then read x and y off right, down.
  const Vec3 d = p - eye_;
  const float depth = dot(d, forward_);
  if (!(depth > 0)) return std::nullopt;
  const Vec3 s = d / depth;
  return Vec2{width_ * 0.5f + dot(s, right_) * inv_right2_, height_ * 0.5f + dot(s, down_) * inv_down2_};
}

std::optional<uint32_t> CameraProjection::pixel_of(Vec3 p) const {
  const std::optional<Vec2> xy = project(p);
  if (!xy || !(xy->x >= 0) || !(xy->y >= 0) || !(xy->x < float(width_)) || !(xy->y < float(height_)))
    return std::nullopt;
  const uint32_t x = std::min(uint32_t(xy->x), width_ - 1), y = std::min(uint32_t(xy->y), height_ - 1);
  return y * width_ + x;
}

bool eye_sees(const RayScene& scene, Vec3 p, Vec3 ng, Vec3 eye) {
  const Vec3 to_eye = eye - p;
  // The other side of the surface (a two-sided wall seen from behind) is another radiance.
  if (!(dot(ng, to_eye) > 0)) return false;
  return !scene.occluded(spawn_ray_to(p, ng, eye));
}

std::optional<uint32_t> reproject(const RayScene& scene, const CameraProjection& to, Vec3 p, Vec3 ng,
                                  uint64_t& shadow_rays) {
  const std::optional<uint32_t> pixel = to.pixel_of(p);
  if (!pixel || !(dot(ng, to.eye() - p) > 0)) return std::nullopt;  // no ray for a back-facing eye
  ++shadow_rays;
  return eye_sees(scene, p, ng, to.eye()) ? pixel : std::nullopt;
}

}  // namespace obscura
