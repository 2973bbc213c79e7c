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

class RayStream {
 public:
  void clear() { rays_.clear(); }
  size_t size() const { return rays_.size(); }

  // Appends `ray`; its index is the size before the call.
  void push(const Ray& ray) {
    RTCRayHit& rh = rays_.emplace_back();
    rh.ray.org_x = ray.origin.x;
    rh.ray.org_y = ray.origin.y;
    rh.ray.org_z = ray.origin.z;
    rh.ray.dir_x = ray.direction.x;
    rh.ray.dir_y = ray.direction.y;
    rh.ray.dir_z = ray.direction.z;
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = ray.tmax;
    rh.ray.time = 0.0f;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  }

  // Ray `i` as pushed (tmax as pushed, even after a query shortened it).
  Ray ray(size_t i, float tmax) const {
    const RTCRay& r = rays_[i].ray;
    return Ray{{r.org_x, r.org_y, r.org_z}, {r.dir_x, r.dir_y, r.dir_z}, tmax};
  }

  // After RayScene::intersect(stream): the closest hit of ray `i`, if any.
  bool hit(size_t i, Hit* hit) const {
    const RTCRayHit& rh = rays_[i];
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
    hit->t = rh.ray.tfar;
    hit->object = rh.hit.geomID;
    hit->triangle = rh.hit.primID;
    hit->b1 = rh.hit.u;
    hit->b2 = rh.hit.v;
    return true;
  }

  // After RayScene::occluded(stream): whether anything blocks ray `i`.
  bool occluded(size_t i) const { return rays_[i].ray.tfar < 0.0f; }  // Embree sets -inf on a hit

 private:
  friend class RayScene;
  std::vector<RTCRayHit> rays_;
};

}  // namespace obscura
