// Many independent rays traced by one call (RayScene::intersect(RayStream&)): back to back, or as
// Embree's packet streams on tiny scenes. For the short obscurance rays of many points at once:
// traced together they keep Embree's traversal code and branch history warm, where single rays
// interleaved with sample generation and shading lose 7-20 % of its rate (bench/ray_probe.cpp).
// Reused between batches without reallocating.
#pragma once

#include <embree3/rtcore.h>

#include <vector>

#include "accel/ray.h"

namespace obscura {

// The one translation between obscura's rays and hits and Embree's, for single rays and streams
// alike (so a stream traced ray by ray answers exactly as RayScene::intersect(ray)).
namespace detail {
inline void fill_ray(const Ray& ray, RTCRay& r) {
  r.org_x = ray.origin.x;
  r.org_y = ray.origin.y;
  r.org_z = ray.origin.z;
  r.dir_x = ray.direction.x;
  r.dir_y = ray.direction.y;
  r.dir_z = ray.direction.z;
  r.tnear = 0.0f;
  r.tfar = ray.tmax;
  r.time = 0.0f;
  r.mask = 0xFFFFFFFFu;
  r.id = 0;
  r.flags = 0;
}

inline void fill_ray_hit(const Ray& ray, RTCRayHit& rh) {
  fill_ray(ray, rh.ray);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

// The closest hit Embree left in `rh`, if any.
inline bool read_hit(const RTCRayHit& rh, Hit* hit) {
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  hit->t = rh.ray.tfar;
  hit->object = rh.hit.geomID;
  hit->triangle = rh.hit.primID;
  hit->b1 = rh.hit.u;
  hit->b2 = rh.hit.v;
  return true;
}
}  // namespace detail

class RayStream {
 public:
  void clear() { rays_.clear(); }
  size_t size() const { return rays_.size(); }

  // Appends `ray`; its index is the size before the call.
  void push(const Ray& ray) { detail::fill_ray_hit(ray, rays_.emplace_back()); }

  // Ray `i` as pushed, with `tmax` (a query shortens the stored one to its hit).
  Ray ray(size_t i, float tmax) const {
    const RTCRay& r = rays_[i].ray;
    return Ray{{r.org_x, r.org_y, r.org_z}, {r.dir_x, r.dir_y, r.dir_z}, tmax};
  }

  // After RayScene::intersect(stream): the closest hit of ray `i`, if any.
  bool hit(size_t i, Hit* hit) const { return detail::read_hit(rays_[i], hit); }

  // After RayScene::occluded(stream): whether anything blocks ray `i`.
  bool occluded(size_t i) const { return rays_[i].ray.tfar < 0.0f; }  // Embree sets -inf on a hit

 private:
  friend class RayScene;
  std::vector<RTCRayHit> rays_;
};

}  // namespace obscura
