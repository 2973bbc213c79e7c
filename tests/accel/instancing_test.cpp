// RayScene with dynamic objects (Embree instances of their own BVH): the same hits as a flat scene
// of the same meshes, at the identity and after moves (against a flat scene of the mesh moved on
// the CPU), bounds that follow the moves, and alpha cut-outs on an instance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "core/error.h"
#include "geometry/primitives.h"
#include "sampling/hash.h"
#include "sampling/warp.h"
#include "scene/scene_loader.h"
#include "support/object_lookup.h"

namespace obscura {
namespace {

using obscura::testing::object_named;

// `scene` with object `object`'s mesh moved on the CPU, as the scene loader places meshes.
Scene moved_copy(const Scene& scene, uint32_t object, const Transform& t) {
  Scene s;  // what the ray scene reads (Scene is not copyable)
  s.source = scene.source;
  s.materials = scene.materials;
  s.objects = scene.objects;
  s.objects[object].mesh.apply(t);
  return s;
}

// Random rays from points inside `box` (grown a little) in uniform directions, some limited.
std::vector<Ray> random_rays(const Bounds3& box, size_t count, uint64_t seed) {
  std::vector<Ray> rays;
  const Vec3 d = box.diagonal();
  for (uint64_t i = 0; i < count; ++i) {
    const auto u = [&](uint64_t k) { return hash_to_float(hash_combine(hash_combine(seed, i), k)); };
    const Vec3 o = box.lo + Vec3(d.x * (1.2f * u(1) - 0.1f), d.y * (1.2f * u(2) - 0.1f), d.z * (1.2f * u(3) - 0.1f));
    const float tmax = i % 3 == 0 ? 0.3f * std::max({d.x, d.y, d.z}) : std::numeric_limits<float>::infinity();
    rays.push_back({o, uniform_sphere({u(4), u(5)}), tmax});
  }
  return rays;
}

struct Comparison {
  size_t rays = 0, hits = 0, on_dynamic = 0, mismatched = 0;
  double worst_t = 0;  // largest |t_a - t_b| / tolerance among matching hits
  double worst_normal = 0;  // largest 1 - dot of the geometric or shading normals
  double worst_position = 0;  // largest |p_a - p_b| / tolerance
};

// Compares the closest hits and any-hit answers of `a` and `b` on `rays`. A mismatch (different
// object or triangle, hit against miss) is allowed only for rays meeting an edge within float
// precision; callers bound their share.
Comparison compare(const RayScene& a, const RayScene& b, const std::vector<Ray>& rays, uint32_t dynamic_object) {
  Comparison c;
  const Vec3 d = a.bounds().diagonal();
  const float scale = std::max({d.x, d.y, d.z, 1.0f});
  for (const Ray& ray : rays) {
    ++c.rays;
    Hit ha, hb;
    const bool fa = a.intersect(ray, &ha), fb = b.intersect(ray, &hb);
    if (fa != fb || (fa && (ha.object != hb.object || ha.triangle != hb.triangle))) {
      ++c.mismatched;
      continue;
    }
    if (a.occluded(ray) != fa || b.occluded(ray) != fb) ++c.mismatched;
    if (!fa) continue;
    ++c.hits;
    if (ha.object == dynamic_object) ++c.on_dynamic;
    const SurfacePoint sa = a.surface(ray, ha), sb = b.surface(ray, hb);
    // The instance intersects the ray moved into rest space: a few float ULPs of the coordinates,
    // amplified at grazing angles.
    const float cosine = std::max(0.05f, std::fabs(dot(ray.direction, sa.geometric_normal)));
    const float tolerance = 64 * 0x1p-23f * (scale + ha.t) / cosine;
    c.worst_t = std::max(c.worst_t, double(std::fabs(ha.t - hb.t)) / tolerance);
    c.worst_position = std::max(c.worst_position, double(length(sa.position - sb.position)) / tolerance);
    c.worst_normal = std::max({c.worst_normal, 1.0 - dot(sa.geometric_normal, sb.geometric_normal),
                               1.0 - dot(sa.shading_normal, sb.shading_normal)});
    EXPECT_EQ(sa.front_face, sb.front_face);
    EXPECT_EQ(sa.material, sb.material);
  }
  return c;
}

void expect_same(const Comparison& c, size_t min_dynamic_hits) {
  EXPECT_GE(c.on_dynamic, min_dynamic_hits) << "too few rays meet the moving object to test it";
  // Rays within float precision of an edge may pick the neighbour: a few in 10^5.
  EXPECT_LE(c.mismatched, c.rays / 2000) << c.mismatched << " of " << c.rays << " rays answered differently";
  EXPECT_LE(c.worst_t, 1.0) << "t differs by " << c.worst_t << " tolerances";
  EXPECT_LE(c.worst_position, 1.0) << "positions differ by " << c.worst_position << " tolerances";
  EXPECT_LE(c.worst_normal, 1e-5);
}

void expect_bounds_equal(const Bounds3& a, const Bounds3& b) {
  EXPECT_EQ(a.lo.x, b.lo.x); EXPECT_EQ(a.lo.y, b.lo.y); EXPECT_EQ(a.lo.z, b.lo.z);
  EXPECT_EQ(a.hi.x, b.hi.x); EXPECT_EQ(a.hi.y, b.hi.y); EXPECT_EQ(a.hi.z, b.hi.z);
}

TEST(Instancing, IdentityInstancesAnswerAsTheFlatScene) {
  EmbreeDevice device;
  const Scene scene = load_scene("builtin:cornell-box");
  const uint32_t tall = object_named(scene, "tall_block"), short_block = object_named(scene, "short_block");
  const RayScene flat(device, scene);
  const RayScene one(device, scene, {{tall}});
  const RayScene two(device, scene, {{tall, short_block}});
  const RayScene per_object(device, scene, {{tall}, StaticLayout::kPerObject});
  EXPECT_FALSE(flat.has_dynamic_objects());
  EXPECT_TRUE(one.is_dynamic(tall) && !one.is_dynamic(short_block));
  const std::vector<Ray> rays = random_rays(scene.bounds(), 50000, 1);
  expect_same(compare(one, flat, rays, tall), 500);
  expect_same(compare(two, flat, rays, tall), 500);
  expect_same(compare(per_object, flat, rays, tall), 500);
  expect_bounds_equal(per_object.bounds(), flat.bounds());
  expect_bounds_equal(one.bounds(), flat.bounds());
}

TEST(Instancing, MovedInstancesAnswerAsAFlatSceneOfTheMovedMesh) {
  EmbreeDevice device;
  const Scene scene = load_scene("builtin:cornell-box");
  const uint32_t tall = object_named(scene, "tall_block");
  RayScene moving(device, scene, {{tall}});
  const Vec3 c = scene.objects[tall].mesh.bounds().center();
  // Translations and rotations about the block's centre, one also scaled, one far outside.
  const std::vector<Transform> poses = {
      Transform::translate({0.1f, 0, -0.05f}),
      Transform::translate(c) * Transform::rotate(30, {0, 1, 0}) * Transform::translate(-c),
      Transform::translate(c + Vec3(-0.15f, 0.05f, 0.1f)) * Transform::rotate(75, {1, 1, 0}) *
          Transform::scale({0.7f, 0.7f, 0.7f}) * Transform::translate(-c),
      Transform::translate({3, 0, 0}),
  };
  for (size_t k = 0; k < poses.size(); ++k) {
    SCOPED_TRACE(k);
    moving.set_transform(tall, poses[k]);
    moving.commit();
    const Scene moved = moved_copy(scene, tall, poses[k]);
    const RayScene flat(device, moved);
    expect_bounds_equal(moving.bounds(), flat.bounds());
    expect_bounds_equal(moving.object_bounds(tall), moved.objects[tall].mesh.bounds());
    const std::vector<Ray> rays = random_rays(moved.objects[tall].mesh.bounds(), 20000, 10 + k);
    expect_same(compare(moving, flat, rays, tall), 2000);
  }
}

TEST(Instancing, PendingTransformsApplyAtCommit) {
  EmbreeDevice device;
  const Scene scene = load_scene("builtin:cornell-box");
  const uint32_t tall = object_named(scene, "tall_block");
  RayScene moving(device, scene, {{tall}});
  const Bounds3 rest = moving.object_bounds(tall);
  moving.set_transform(tall, Transform::translate({1, 0, 0}));
  expect_bounds_equal(moving.object_bounds(tall), rest);  // not yet committed
  moving.commit();
  EXPECT_EQ(moving.object_bounds(tall).lo.x, rest.lo.x + 1.0f);
  EXPECT_EQ(moving.bounds().hi.x, std::max(scene.bounds().hi.x, rest.hi.x + 1.0f));
  moving.set_transform(tall, Transform());
  moving.commit();
  expect_bounds_equal(moving.object_bounds(tall), rest);
}

TEST(Instancing, RefusesStaticObjectsAndBadTransforms) {
  EmbreeDevice device;
  const Scene scene = load_scene("builtin:cornell-box");
  const uint32_t tall = object_named(scene, "tall_block");
  RayScene moving(device, scene, {{tall}});
  EXPECT_THROW(moving.set_transform(tall + 1, Transform()), InputError);
  EXPECT_THROW(moving.set_transform(tall, Transform::translate({NAN, 0, 0})), InputError);
  EXPECT_THROW(RayScene(device, scene, {{99}}), InputError);
  EXPECT_THROW(RayScene(device, scene, {{tall, tall}}), InputError);
}

TEST(Instancing, AlphaCutOnAnInstance) {
  // A card with a checker alpha (bilinear, cut at 0.5): half of it is holes. Moved as an
  // instance it must let the same rays through as a flat card moved on the CPU.
  Scene scene;
  scene.source = "test:card";
  Material card;
  card.name = "card";
  card.alpha_texture = std::make_shared<const Texture>(2, 2, std::vector<Rgb>(4, Rgb(1.0f)),
                                                       std::vector<float>{1, 0, 0, 1});
  const uint32_t m = scene.add_material(card);
  Material wall;
  wall.name = "wall";
  const uint32_t w = scene.add_material(wall);
  scene.objects.push_back({"card", make_quad({-1, 0, -1}, {2, 0, 0}, {0, 0, 2}), m});
  scene.objects.push_back({"wall", make_quad({-3, -2, -3}, {6, 0, 0}, {0, 0, 6}), w});
  EmbreeDevice device;
  RayScene moving(device, scene, {{0}});
  const Transform pose = Transform::translate({0.3f, 0.5f, -0.2f}) * Transform::rotate(20, {1, 0, 0});
  moving.set_transform(0, pose);
  moving.commit();
  const Scene moved = moved_copy(scene, 0, pose);  // the ray scene keeps a reference
  const RayScene flat(device, moved);
  // Rays straight down onto the card from above.
  std::vector<Ray> rays;
  for (uint64_t i = 0; i < 20000; ++i) {
    const Vec3 o(1.8f * hash_to_float(hash_combine(i, 1)) - 0.6f, 3, 1.8f * hash_to_float(hash_combine(i, 2)) - 1.1f);
    rays.push_back({o, {0, -1, 0}});
  }
  size_t on_card = 0, through = 0;
  for (const Ray& ray : rays) {
    Hit h;
    if (moving.intersect(ray, &h)) (h.object == 0 ? on_card : through) += 1;
  }
  EXPECT_GT(on_card, rays.size() / 5);
  EXPECT_GT(through, rays.size() / 5);
  expect_same(compare(moving, flat, rays, 0), rays.size() / 5);
}

}  // namespace
}  // namespace obscura
