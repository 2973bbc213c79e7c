// OcclusionStream::push_from_point: the rays of a surface point at once, 16 at a time with AVX-512
// or ray by ray. Both must trace exactly spawn_ray's rays (origin on the side each direction
// leaves by), answer each as RayScene::occluded does, and build the same packets as push().
#include <gtest/gtest.h>

#include <map>
#include <vector>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "accel/ray_stream.h"
#include "core/frame.h"
#include "sampling/cosine_directions.h"
#include "sampling/hash.h"
#include "sampling/warp.h"
#include "scene/scene_loader.h"

namespace obscura {
namespace {

// Surface points of the kitchen seen from its centre, with directions about each shading normal
// (cosine-distributed, as ambient occlusion's) or, for every fourth point, about a tilted normal
// so that some directions leave below the surface (the `below` origin).
struct Point {
  Vec3 position, normal;
  std::vector<float> x, y, z;
};

std::vector<Point> points(const RayScene& rs, uint32_t count) {
  std::vector<Point> out;
  const Vec3 centre = rs.bounds().center();
  for (uint64_t i = 0; out.size() < count; ++i) {
    const Ray ray{centre, uniform_sphere({hash_to_float(hash_combine(i, 1)), hash_to_float(hash_combine(i, 2))})};
    Hit hit;
    if (!rs.intersect(ray, &hit)) continue;
    const SurfacePoint sp = rs.surface(ray, hit);
    // 1 to 40 rays: a tail of fewer than 16, exactly 16, and several chunks of 16.
    const uint32_t n = 1 + static_cast<uint32_t>(hash_combine(i, 3) % 40);
    std::vector<Vec2> u(n);
    for (uint32_t k = 0; k < n; ++k) u[k] = {hash_to_float(hash_combine(i, 4 + 2 * k)), hash_to_float(hash_combine(i, 5 + 2 * k))};
    const Vec3 about = out.size() % 4 == 3 ? normalize(sp.shading_normal + Vec3(0.9f, -0.7f, 0.8f)) : sp.shading_normal;
    Point p{sp.position, sp.geometric_normal, std::vector<float>(n), std::vector<float>(n), std::vector<float>(n)};
    cosine_directions(Frame(about), u.data(), n, p.x.data(), p.y.data(), p.z.data());
    out.push_back(std::move(p));
  }
  return out;
}

// Fills `stream` with every point's rays (point j tagged j), ray by ray for every fifth point
// (push(), spawn_ray's rays), the others with push_from_point; returns each ray's slot (push()
// rays: none).
std::vector<std::vector<uint32_t>> fill(OcclusionStream& stream, const std::vector<Point>& pts, float tmax) {
  std::vector<std::vector<uint32_t>> slots(pts.size());
  stream.clear();
  for (size_t j = 0; j < pts.size(); ++j) {
    const Point& p = pts[j];
    const uint32_t n = static_cast<uint32_t>(p.x.size());
    if (j % 5 == 4) {
      for (uint32_t k = 0; k < n; ++k)
        stream.push(spawn_ray(p.position, p.normal, {p.x[k], p.y[k], p.z[k]}, tmax), static_cast<uint32_t>(j));
      continue;
    }
    slots[j].resize(n);
    stream.push_from_point(offset_origin(p.position, p.normal), offset_origin(p.position, -p.normal), p.normal,
                           p.x.data(), p.y.data(), p.z.data(), n, tmax, static_cast<uint32_t>(j), slots[j].data());
  }
  return slots;
}

TEST(OcclusionStream, PushFromPointAnswersAsSpawnRays) {
  const Scene scene = load_scene("builtin:kitchen-vase");
  EmbreeDevice device(1);
  const RayScene rs(device, scene);
  const float tmax = 0.1f * length(rs.bounds().diagonal());
  const std::vector<Point> pts = points(rs, 400);
  for (const auto loop : {OcclusionStream::PushLoop::kFastest, OcclusionStream::PushLoop::kScalar}) {
    OcclusionStream stream(loop);
    for (int pass = 0; pass < 2; ++pass) {  // the second pass reuses the warm stream
      const auto slots = fill(stream, pts, tmax);
      rs.occluded(stream);
      size_t rays = 0, blocked = 0, differing = 0, below = 0;
      std::vector<uint32_t> expected_per_tag(pts.size()), seen_per_tag(pts.size(), 0);
      for (size_t j = 0; j < pts.size(); ++j) {
        const Point& p = pts[j];
        expected_per_tag[j] = static_cast<uint32_t>(p.x.size());
        rays += p.x.size();
        for (size_t k = 0; k < slots[j].size(); ++k) {
          const Vec3 dir{p.x[k], p.y[k], p.z[k]};
          const bool single = rs.occluded(spawn_ray(p.position, p.normal, dir, tmax));
          differing += stream.occluded(slots[j][k]) != single;
          blocked += single;
          below += dot(p.normal, dir) < 0;
        }
      }
      ASSERT_EQ(stream.size(), rays);
      stream.for_each([&](uint32_t tag, bool) {
        ASSERT_LT(tag, pts.size());
        ++seen_per_tag[tag];
      });
      EXPECT_EQ(seen_per_tag, expected_per_tag);  // every ray once, under its point's tag
      EXPECT_EQ(differing, 0u);
      EXPECT_GT(blocked, rays / 20);  // both answers occur, and both origins
      EXPECT_LT(blocked, rays - rays / 20);
      EXPECT_GT(below, rays / 50);
    }
  }
}

// The same packets either way: ray by ray, push_from_point opens packets as push() does, so the
// streams answer in the same order; with AVX-512 the packets are numbered differently but hold
// the same rays in the same lanes.
TEST(OcclusionStream, PushLoopsMakeTheSamePackets) {
  const Scene scene = load_scene("builtin:kitchen-vase");
  EmbreeDevice device(1);
  const RayScene rs(device, scene);
  const float tmax = 0.1f * length(rs.bounds().diagonal());
  const std::vector<Point> pts = points(rs, 300);
  OcclusionStream scalar(OcclusionStream::PushLoop::kScalar), fastest, one_by_one;
  const auto scalar_slots = fill(scalar, pts, tmax), fastest_slots = fill(fastest, pts, tmax);
  one_by_one.clear();
  for (size_t j = 0; j < pts.size(); ++j)
    for (size_t k = 0; k < pts[j].x.size(); ++k)
      one_by_one.push(spawn_ray(pts[j].position, pts[j].normal, {pts[j].x[k], pts[j].y[k], pts[j].z[k]}, tmax),
                      static_cast<uint32_t>(j));
  for (OcclusionStream* s : {&scalar, &fastest, &one_by_one}) rs.occluded(*s);
  std::vector<std::pair<uint32_t, bool>> scalar_order, push_order;
  scalar.for_each([&](uint32_t tag, bool occluded) { scalar_order.emplace_back(tag, occluded); });
  one_by_one.for_each([&](uint32_t tag, bool occluded) { push_order.emplace_back(tag, occluded); });
  EXPECT_EQ(scalar_order, push_order);
  std::map<uint32_t, uint32_t> packet;  // scalar's packet -> fastest's
  size_t compared = 0;
  for (size_t j = 0; j < pts.size(); ++j)
    for (size_t k = 0; k < scalar_slots[j].size(); ++k) {
      const uint32_t a = scalar_slots[j][k], b = fastest_slots[j][k];
      ASSERT_EQ(a % 16, b % 16) << "point " << j << " ray " << k;  // the lane
      const auto [it, inserted] = packet.emplace(a / 16, b / 16);
      ASSERT_EQ(it->second, b / 16) << "point " << j << " ray " << k;
      EXPECT_EQ(scalar.occluded(a), fastest.occluded(b));
      ++compared;
    }
  EXPECT_GT(compared, 3000u);
  std::map<uint32_t, uint32_t> inverse;  // and no two of scalar's packets share one of fastest's
  for (const auto& [a, b] : packet) EXPECT_TRUE(inverse.emplace(b, a).second);
}

}  // namespace
}  // namespace obscura
