#include "accel/ray_stream.h"

#include <immintrin.h>

#include <algorithm>

namespace obscura {

OcclusionStream::OcclusionStream(PushLoop loop)
    : avx512_(loop == PushLoop::kFastest && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("bmi2")) {}

void OcclusionStream::reserve(uint32_t packets) {
  while (packets_.size() < packets) {
    RTCRay16& r = packets_.emplace_back();
    // The fields every ray shares, set once per packet's life (Embree changes only tfar);
    // the pushes write the rest.
    for (uint32_t i = 0; i < kWidth; ++i) {
      r.tnear[i] = 0.0f;
      r.time[i] = 0.0f;
      r.mask[i] = 0xFFFFFFFFu;
      r.flags[i] = 0;
    }
  }
  if (fill_.size() < packets_.size()) fill_.resize(packets_.size());
}

void OcclusionStream::push_from_point(const Vec3& above, const Vec3& below, const Vec3& normal, const float* x,
                                      const float* y, const float* z, uint32_t n, float tmax, uint32_t tag,
                                      uint32_t* slots) {
  // An octant opens a packet on its first ray and after every kWidth more: room for the most
  // this call can open, so the loops neither reallocate nor check.
  reserve(packet_count_ + (n + kOctants * (kWidth - 1)) / kWidth);
  if (avx512_)
    push_rays_avx512(above, below, normal, x, y, z, n, tmax, tag, slots);
  else
    push_rays(above, below, normal, x, y, z, n, tmax, tag, slots);
  size_ += n;
}

void OcclusionStream::push_rays(const Vec3& above, const Vec3& below, const Vec3& normal, const float* x,
                                const float* y, const float* z, uint32_t n, float tmax, uint32_t tag,
                                uint32_t* slots) {
  // The loop's state in locals: stores into the packets cannot then alias it.
  RTCRay16* const packets = packets_.data();
  uint32_t count = packet_count_;
  std::array<Open, kOctants> open = open_;
  for (uint32_t k = 0; k < n; ++k) {
    const float dx = x[k], dy = y[k], dz = z[k];
    const bool up = normal.x * dx + normal.y * dy + normal.z * dz >= 0;  // dot(normal, d), as spawn_ray
    Open& o = open[octant(dx, dy, dz)];
    if (o.fill == kWidth) o = Open{count++, 0};
    RTCRay16& r = packets[o.packet];
    const uint32_t i = o.fill++;
    r.org_x[i] = up ? above.x : below.x;
    r.org_y[i] = up ? above.y : below.y;
    r.org_z[i] = up ? above.z : below.z;
    r.dir_x[i] = dx;
    r.dir_y[i] = dy;
    r.dir_z[i] = dz;
    r.tfar[i] = tmax;
    r.id[i] = tag;
    slots[k] = o.packet * kWidth + i;
  }
  packet_count_ = count;
  open_ = open;
}

// 16 rays at a time: an octant's rays of the 16 are compressed to the front of each field's
// vector and stored at the octant's packet's fill in one masked store per field, so rays land
// where push_rays puts them (an octant's rays in push order, a new packet every kWidth), only
// packets are numbered differently. Per ray the stores of push_rays were most of the cost
// outside Embree of an ambient-occlusion render.
[[gnu::target("avx512f,bmi2")]] void OcclusionStream::push_rays_avx512(const Vec3& above, const Vec3& below,
                                                                      const Vec3& normal, const float* x,
                                                                      const float* y, const float* z, uint32_t n,
                                                                      float tmax, uint32_t tag, uint32_t* slots) {
  RTCRay16* const packets = packets_.data();
  uint32_t count = packet_count_;
  std::array<Open, kOctants> open = open_;
  const __m512 zero = _mm512_setzero_ps();
  const __m512 nx = _mm512_set1_ps(normal.x), ny = _mm512_set1_ps(normal.y), nz = _mm512_set1_ps(normal.z);
  const __m512 far = _mm512_set1_ps(tmax);
  const __m512i tags = _mm512_set1_epi32(static_cast<int>(tag));
  const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  for (uint32_t k0 = 0; k0 < n; k0 += kWidth) {
    const uint32_t m = std::min(kWidth, n - k0);
    const __mmask16 live = static_cast<__mmask16>((1u << m) - 1);
    const __m512 dx = _mm512_maskz_loadu_ps(live, x + k0), dy = _mm512_maskz_loadu_ps(live, y + k0),
                 dz = _mm512_maskz_loadu_ps(live, z + k0);
    // dot(normal, d) >= 0 in push_rays' order of operations (no contraction), so the same side.
    const __m512 dot = _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(nx, dx), _mm512_mul_ps(ny, dy)), _mm512_mul_ps(nz, dz));
    const __mmask16 up = _mm512_cmp_ps_mask(dot, zero, _CMP_GE_OQ);
    const __m512 ox = _mm512_mask_blend_ps(up, _mm512_set1_ps(below.x), _mm512_set1_ps(above.x));
    const __m512 oy = _mm512_mask_blend_ps(up, _mm512_set1_ps(below.y), _mm512_set1_ps(above.y));
    const __m512 oz = _mm512_mask_blend_ps(up, _mm512_set1_ps(below.z), _mm512_set1_ps(above.z));
    const uint32_t neg_x = _mm512_cmp_ps_mask(dx, zero, _CMP_LT_OQ), neg_y = _mm512_cmp_ps_mask(dy, zero, _CMP_LT_OQ),
                   neg_z = _mm512_cmp_ps_mask(dz, zero, _CMP_LT_OQ);
    __m512i slot = _mm512_setzero_si512();
    for (uint32_t oct = 0; oct < kOctants; ++oct) {
      uint32_t rays = live & (oct & 1 ? neg_x : ~neg_x) & (oct & 2 ? neg_y : ~neg_y) & (oct & 4 ? neg_z : ~neg_z);
      while (rays != 0) {
        Open& o = open[oct];
        if (o.fill == kWidth) o = Open{count++, 0};
        const uint32_t take = std::min<uint32_t>(_mm_popcnt_u32(rays), kWidth - o.fill);
        const __mmask16 chosen = static_cast<__mmask16>(_pdep_u32((1u << take) - 1, rays));  // the first `take`
        const __mmask16 to = static_cast<__mmask16>((1u << take) - 1);
        RTCRay16& r = packets[o.packet];
        const uint32_t f = o.fill;
        _mm512_mask_storeu_ps(&r.org_x[f], to, _mm512_maskz_compress_ps(chosen, ox));
        _mm512_mask_storeu_ps(&r.org_y[f], to, _mm512_maskz_compress_ps(chosen, oy));
        _mm512_mask_storeu_ps(&r.org_z[f], to, _mm512_maskz_compress_ps(chosen, oz));
        _mm512_mask_storeu_ps(&r.dir_x[f], to, _mm512_maskz_compress_ps(chosen, dx));
        _mm512_mask_storeu_ps(&r.dir_y[f], to, _mm512_maskz_compress_ps(chosen, dy));
        _mm512_mask_storeu_ps(&r.dir_z[f], to, _mm512_maskz_compress_ps(chosen, dz));
        _mm512_mask_storeu_ps(&r.tfar[f], to, far);
        _mm512_mask_storeu_epi32(&r.id[f], to, tags);
        // The chosen rays' slots: o.packet * kWidth + f, + 1, ... in push order.
        slot = _mm512_mask_expand_epi32(slot, chosen,
                                        _mm512_add_epi32(lane, _mm512_set1_epi32(static_cast<int>(o.packet * kWidth + f))));
        o.fill += take;
        rays &= ~uint32_t{chosen};
      }
    }
    _mm512_mask_storeu_epi32(slots + k0, live, slot);
  }
  packet_count_ = count;
  open_ = open;
}

void OcclusionStream::close_packets() {
  // Packets opened since the last close are full, but for the octants' open ones.
  std::fill(fill_.begin() + closed_, fill_.begin() + packet_count_, kWidth);
  closed_ = packet_count_;
  for (Open& open : open_) {
    if (open.fill < kWidth) fill_[open.packet] = open.fill;
    open = Open{};
  }
}

}  // namespace obscura
