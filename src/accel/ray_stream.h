// Many independent rays traced by one call. RayStream (RayScene::intersect(RayStream&), closest
// hits): back to back, or as Embree's packet streams on tiny scenes or for coherent rays. For the
// short obscurance rays of many points at once: traced together they keep Embree's traversal code
// and branch history warm, where single rays interleaved with sample generation and shading lose
// 7-20 % of its rate (bench/ray_probe.cpp). OcclusionStream (RayScene::occluded(OcclusionStream&),
// any hit): Embree's 16-wide ray packets, the rays sorted by direction octant as they are pushed.
// Both are reused between batches without reallocating.
#pragma once

#include <embree3/rtcore.h>

#include <array>
#include <cstdint>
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
  void push(const Ray& ray) {
    RTCRayHit rh;  // filled here, not zeroed by emplace_back first
    detail::fill_ray_hit(ray, rh);
    rays_.push_back(rh);
  }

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

// Any-hit queries for many rays, traced as Embree's 16-wide ray packets. Each ray goes, as it is
// pushed, into the open packet of its direction's octant, so a packet holds rays in one octant
// leaving points pushed close together (the rays of a few hit points): on ambient-occlusion rays
// bench/ao_probe.cpp measured this 1.4-2.6x rtcOccluded1 and 1.1-1.8x rtcOccluded1M streams on
// scenes of 32 to 1M triangles, and the packets answer as single rays do (no difference in 60 M
// rays). A ray carries a caller's tag (the sample or the ray index it stands for), because the
// answers come back in packet order: for_each(f) calls f(tag, occluded) once per ray.
class OcclusionStream {
 public:
  void clear() {
    packet_count_ = 0;
    open_.fill(Open{});
    size_ = 0;
  }
  size_t size() const { return size_; }
  void push(const Ray& ray, uint32_t tag);
  // After RayScene::occluded(stream).
  template <typename F>
  void for_each(F&& f) const;

 private:
  friend class RayScene;
  static constexpr uint32_t kWidth = 16;
  // The packet an octant's rays go to and its lanes filled (kWidth: none open).
  struct Open {
    uint32_t packet = 0, fill = kWidth;
  };
  void open_packet(Open& open);  // out of line: once per kWidth rays
  void close_packets();          // records the open packets' fill, before tracing
  // Packets in use: the first packet_count_ (the vectors only grow, so a warm stream never
  // clears memory it is about to overwrite).
  std::vector<RTCRay16> packets_;
  std::vector<uint32_t> fill_;  // per packet: its rays, lanes 0 .. fill - 1 (once closed)
  uint32_t packet_count_ = 0;
  std::array<Open, 8> open_{};  // per direction octant
  size_t size_ = 0;
};

inline void OcclusionStream::push(const Ray& ray, uint32_t tag) {
  const Vec3& d = ray.direction;
  Open& open = open_[unsigned(d.x < 0) | unsigned(d.y < 0) << 1 | unsigned(d.z < 0) << 2];
  if (open.fill == kWidth) open_packet(open);
  RTCRay16& r = packets_[open.packet];
  const uint32_t i = open.fill++;
  r.org_x[i] = ray.origin.x;
  r.org_y[i] = ray.origin.y;
  r.org_z[i] = ray.origin.z;
  r.dir_x[i] = d.x;
  r.dir_y[i] = d.y;
  r.dir_z[i] = d.z;
  r.tfar[i] = ray.tmax;
  r.id[i] = tag;
  ++size_;
}

template <typename F>
void OcclusionStream::for_each(F&& f) const {
  for (uint32_t p = 0; p < packet_count_; ++p) {
    const RTCRay16& r = packets_[p];
    for (uint32_t i = 0; i < fill_[p]; ++i) f(r.id[i], r.tfar[i] < 0.0f);  // Embree sets -inf on a hit
  }
}

}  // namespace obscura
