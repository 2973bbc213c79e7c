#include "scene/auto_camera.h"

#include <cmath>

namespace obscura {

Camera frame_bounds(const Bounds3& bounds, Vec3 direction, float fov_degrees) {
  Camera camera;
  if (bounds.empty() || !is_finite(bounds.lo) || !is_finite(bounds.hi)) return camera;
  const Vec3 center = bounds.center();
  float radius = 0.5f * length(bounds.diagonal());
  if (!(radius > 0)) radius = 1.0f;  // a single point: any sensible distance
  const float half_fov = 0.5f * fov_degrees * 3.14159265358979f / 180.0f;
  const float distance = radius / std::sin(half_fov);
  camera.position = center + normalize(direction) * distance;
  camera.look_at = center;
  camera.up = {0, 1, 0};
  camera.fov_degrees = fov_degrees;
  return camera;
}

}  // namespace obscura
