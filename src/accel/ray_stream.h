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
// rays). Answers come back in packet order, so a ray is found again by the caller's tag
// (for_each(f) calls f(tag, occluded) once per ray) or by the slot push_from_point() returned for
// it (occluded(slot)).
class OcclusionStream {
 public:
  // How push_from_point() fills packets: 16 rays at a time with AVX-512 where the CPU has it, or
  // ray by ray; the same packets either way (the choice is for tests and for the benchmark).
  enum class PushLoop { kFastest, kScalar };
  OcclusionStream() : OcclusionStream(PushLoop::kFastest) {}
  explicit OcclusionStream(PushLoop loop);
  void clear() {
    packet_count_ = closed_ = 0;
    open_.fill(Open{});
    size_ = 0;
  }
  size_t size() const { return size_; }
  void push(const Ray& ray, uint32_t tag);
  // The n rays of one surface point with geometric normal `normal`: ray k has direction (x[k],
  // y[k], z[k]) and leaves from `above` where dot(normal, direction) >= 0, else from `below` (so
  // above = offset_origin(p, normal) and below = offset_origin(p, -normal) give spawn_ray's rays),
  // all up to `tmax`, all tagged `tag`; ray k's slot goes to slots[k]. The same packets as n
  // push() calls, for a fraction of their cost (the many rays of ambient occlusion).
  void push_from_point(const Vec3& above, const Vec3& below, const Vec3& normal, const float* x, const float* y,
                       const float* z, uint32_t n, float tmax, uint32_t tag, uint32_t* slots);
  // After RayScene::occluded(stream): the answers, by tag in packet order or by slot.
  template <typename F>
  void for_each(F&& f) const;
  bool occluded(uint32_t slot) const { return packets_[slot / kWidth].tfar[slot % kWidth] < 0.0f; }

 private:
  friend class RayScene;
  static constexpr uint32_t kWidth = 16;
  static constexpr uint32_t kOctants = 8;
  // The packet an octant's rays go to and its lanes filled (kWidth: none open).
  struct Open {
    uint32_t packet = 0, fill = kWidth;
  };
  static uint32_t octant(float x, float y, float z) {
    return unsigned(x < 0) | unsigned(y < 0) << 1 | unsigned(z < 0) << 2;
  }
  void reserve(uint32_t packets);  // out of line: grows the packets, so pushes never reallocate
  // push_from_point's loop, ray by ray or 16 rays at a time (AVX-512); the same packets.
  void push_rays(const Vec3& above, const Vec3& below, const Vec3& normal, const float* x, const float* y,
                 const float* z, uint32_t n, float tmax, uint32_t tag, uint32_t* slots);
  void push_rays_avx512(const Vec3& above, const Vec3& below, const Vec3& normal, const float* x, const float* y,
                        const float* z, uint32_t n, float tmax, uint32_t tag, uint32_t* slots);
  void close_packets();            // records every packet's fill, before tracing
  // Packets in use: the first packet_count_ (the vectors only grow, so a warm stream never
  // clears memory it is about to overwrite).
  std::vector<RTCRay16> packets_;
  std::vector<uint32_t> fill_;  // per packet: its rays, lanes 0 .. fill - 1 (once closed)
  uint32_t packet_count_ = 0;
  uint32_t closed_ = 0;  // packets whose fill_ close_packets() has recorded
  std::array<Open, kOctants> open_{};  // per direction octant
  size_t size_ = 0;
  bool avx512_;  // push_from_point() uses push_rays_avx512()
};

inline void OcclusionStream::push(const Ray& ray, uint32_t tag) {
  const Vec3& d = ray.direction;
  Open& open = open_[octant(d.x, d.y, d.z)];
  if (open.fill == kWidth) {
    if (packet_count_ == packets_.size()) reserve(packet_count_ + 1);
    open = Open{packet_count_++, 0};
  }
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
