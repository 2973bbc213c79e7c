// MovingObjectBake (dissertation 5.1): after random moves the incremental values equal, bit for
// bit, a bake built with the objects already at their final places; only elements within reach of
// the old or new place are recomputed (checked against a brute-force list computed here from the
// moved mesh itself), every element whose value a move changes is in that list, and moving back
// restores the first values exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <set>
#include <vector>

#include "accel/embree_device.h"
#include "bake/moving_object_bake.h"
#include "core/error.h"
#include "geometry/primitives.h"
#include "sampling/hash.h"
#include "scene/scene_loader.h"
#include "support/analytic_scenes.h"
#include "support/object_lookup.h"

namespace obscura {
namespace {

using obscura::testing::object_named;

// The Cornell box with a tessellated floor (its vertices are elements) and a small yellow box
// standing on it; with `mirror`, the back wall is a mirror.
Scene cornell_with_box(bool mirror) {
  Scene scene = load_scene("builtin:cornell-box");
  const uint32_t floor = object_named(scene, "floor");
  TriangleMesh grid = testing::floor_grid(28, 0.27f);
  grid.apply(Transform::translate({0.278f, 0, 0.28f}));
  scene.objects[floor].mesh = grid;
  if (mirror) {
    Material m;
    m.name = "mirror";
    m.diffuse = 0.1f;
    m.specular = 0.85f;
    scene.objects[object_named(scene, "back_wall")].material = scene.add_material(m);
  }
  Material yellow;
  yellow.name = "yellow";
  yellow.color = Rgb(0.8f, 0.7f, 0.1f);
  scene.objects.push_back({"box", make_box({0.1f, 0, 0.1f}, {0.16f, 0.06f, 0.16f}), scene.add_material(yellow)});
  return scene;
}

struct Config {
  BakeSettings bake;
  ObscuranceSettings obscurance;
  RenderSettings render;
};

Config config(BakeTarget target, bool color_bleeding, const std::string& nondiffuse = "reflect-sum", bool ao = false) {
  Config c;
  c.bake.target = target;
  c.bake.rays = 16;
  c.bake.patch_size = 0.04f;
  c.bake.ao = ao;
  c.obscurance.dmax = 0.1f;
  c.obscurance.color_bleeding = color_bleeding;
  c.obscurance.ambient = "analytic";
  c.obscurance.nondiffuse = nondiffuse;
  c.render.sampler = "sobol";
  c.render.seed = 7;
  return c;
}

// A random pose about the box's rest place: a translation within the Cornell box (or, every
// third move, far outside it) and a rotation about a random axis.
Transform random_pose(uint64_t k, Vec3 centre) {
  const auto u = [&](uint64_t d) { return hash_to_float(hash_combine(k, d)); };
  const Vec3 to = k % 3 == 2 ? Vec3(4.0f + u(1), 0.2f, 0) : Vec3(0.05f + 0.45f * u(1), 0.03f + 0.3f * u(2), 0.05f + 0.45f * u(3));
  const Vec3 axis = normalize(Vec3(u(4) - 0.5f, u(5) - 0.5f, u(6) - 0.5f) + Vec3(0, 0.01f, 0));
  return Transform::translate(to) * Transform::rotate(360 * u(7), axis) * Transform::translate(-centre);
}

void expect_same_values(const BakeValues& a, const BakeValues& b) {
  ASSERT_EQ(a.size(), b.size());
  size_t differing = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::memcmp(&a.obscurance[i], &b.obscurance[i], sizeof(Rgb)) != 0 ||
        std::memcmp(&a.std_error[i], &b.std_error[i], sizeof(Rgb)) != 0 || a.rays[i] != b.rays[i])
      ++differing;
  }
  EXPECT_EQ(differing, 0u) << "of " << a.size() << " elements";
  ASSERT_EQ(a.ao.size(), b.ao.size());
  if (!a.ao.empty()) EXPECT_EQ(std::memcmp(a.ao.data(), b.ao.data(), a.ao.size() * sizeof(float)), 0);
}

// Brute force, from the mesh moved here: the elements whose ray origins lie within `reach` (plus
// a patch's size) of the object's box at `pose`.
std::set<uint32_t> within_reach(const Scene& scene, const BakeElements& elements, uint32_t object, const Transform& pose,
                                float reach, float spread) {
  Bounds3 box;
  for (const Vec3& p : scene.objects[object].mesh.positions) box.extend(pose.point(p));
  std::set<uint32_t> out;
  for (uint32_t i = 0; i < elements.elements.size(); ++i) {
    const Vec3 p = elements.elements[i].origin;
    const Vec3 q = min(max(p, box.lo), box.hi);  // nearest point of the box
    if (length(p - q) <= reach + spread + 1e-3f) out.insert(i);
  }
  return out;
}

void run_moves(const Scene& scene, const Config& c, float expected_reach, int moves = 6,
               StaticLayout layout = StaticLayout::kOneBvh) {
  EmbreeDevice device;
  const uint32_t box = object_named(scene, "box");
  const Vec3 centre = scene.objects[box].mesh.bounds().center();
  MovingObjectBake bake(device, scene, c.bake, c.obscurance, c.render, {{box, Transform()}}, layout);
  EXPECT_FLOAT_EQ(bake.reach(), expected_reach);
  const BakeValues first = bake.values();
  const BakeElements& elements = bake.elements();
  const size_t own_first = elements.first_of_object[box], own_last = elements.elements.size();
  ASSERT_GT(own_last, own_first);
  const float spread = c.bake.target == BakeTarget::Patch ? c.bake.patch_size : 0.0f;
  Transform previous;
  BakeValues previous_values = first;
  size_t skipped_some = 0, changed_elsewhere = 0;
  for (int k = 0; k < moves; ++k) {
    SCOPED_TRACE("move " + std::to_string(k));
    const Transform pose = random_pose(100 + k, centre);
    bake.move(box, pose);
    const MovingObjectUpdate u = bake.update();
    ASSERT_EQ(u.moved, std::vector<uint32_t>{box});
    // The from-scratch bake at the final pose.
    const MovingObjectBake reference(device, scene, c.bake, c.obscurance, c.render, {{box, pose}}, layout);
    expect_same_values(bake.values(), reference.values());
    // None recomputed outside reach of the old and new places, and the box's own all recomputed.
    std::set<uint32_t> reach = within_reach(scene, elements, box, previous, expected_reach, spread);
    for (uint32_t i : within_reach(scene, elements, box, pose, expected_reach, spread)) reach.insert(i);
    for (size_t i = own_first; i < own_last; ++i) reach.insert(static_cast<uint32_t>(i));
    const std::set<uint32_t> recomputed(u.recomputed.begin(), u.recomputed.end());
    for (size_t i = own_first; i < own_last; ++i) EXPECT_TRUE(recomputed.count(static_cast<uint32_t>(i)));
    size_t outside = 0;
    for (uint32_t i : u.recomputed) outside += reach.count(i) ? 0 : 1;
    EXPECT_EQ(outside, 0u) << "elements recomputed out of reach";
    // Every element the move changed (from-scratch before against from-scratch after) is in reach,
    // and was recomputed and reported.
    const std::set<uint32_t> changed(u.changed.begin(), u.changed.end());
    size_t changed_out_of_reach = 0, unreported = 0;
    for (uint32_t i = 0; i < elements.elements.size(); ++i) {
      if (std::memcmp(&previous_values.obscurance[i], &reference.values().obscurance[i], sizeof(Rgb)) == 0) continue;
      changed_out_of_reach += reach.count(i) ? 0 : 1;
      unreported += changed.count(i) ? 0 : 1;
      if (i < own_first) ++changed_elsewhere;
    }
    EXPECT_EQ(changed_out_of_reach, 0u);
    EXPECT_EQ(unreported, 0u);
    if (recomputed.size() < elements.elements.size()) ++skipped_some;
    previous = pose;
    previous_values = reference.values();  // from scratch, so this check does not lean on the incremental one
  }
  EXPECT_GT(skipped_some, 0u) << "the query never skipped anything: the test shows nothing";
  EXPECT_GT(changed_elsewhere, 0u) << "no move changed another object's element: the test shows nothing";
  // Back to the rest pose: the first values exactly.
  bake.move(box, Transform());
  bake.update();
  expect_same_values(bake.values(), first);
}

TEST(MovingObjectBake, VertexPlainEqualsFromScratch) {
  const Scene scene = cornell_with_box(false);
  run_moves(scene, config(BakeTarget::Vertex, false), 0.1f);
}

TEST(MovingObjectBake, StaticObjectsPerBvhEqualsFromScratch) {
  const Scene scene = cornell_with_box(true);
  run_moves(scene, config(BakeTarget::Vertex, true), 0.1f, 5, StaticLayout::kPerObject);
}

TEST(MovingObjectBake, VertexColourBleedingWithAoEqualsFromScratch) {
  const Scene scene = cornell_with_box(false);
  run_moves(scene, config(BakeTarget::Vertex, true, "reflect-sum", true), 0.1f);
}

TEST(MovingObjectBake, PatchColourBleedingEqualsFromScratch) {
  const Scene scene = cornell_with_box(false);
  run_moves(scene, config(BakeTarget::Patch, true), 0.1f);
}

TEST(MovingObjectBake, MirrorReflectSumEqualsFromScratch) {
  const Scene scene = cornell_with_box(true);
  run_moves(scene, config(BakeTarget::Patch, true, "reflect-sum"), 0.1f);
  run_moves(scene, config(BakeTarget::Vertex, false, "reflect-sum"), 0.1f);
}

TEST(MovingObjectBake, MirrorReflectDistanceReachesMaxEventsTimesDmax) {
  const Scene scene = cornell_with_box(true);
  Config c = config(BakeTarget::Vertex, true, "reflect-distance");
  c.obscurance.dmax = 0.03f;  // 8 segments of 0.03: a reach of 0.24, less than the box
  run_moves(scene, c, 0.24f);
}

TEST(MovingObjectBake, MirrorAmbientPolicyPrunesByHemisphere) {
  const Scene scene = cornell_with_box(true);
  EmbreeDevice device;
  const Config c = config(BakeTarget::Vertex, true, "ambient");
  MovingObjectBake bake(device, scene, c.bake, c.obscurance, c.render, {{object_named(scene, "box"), Transform()}});
  EXPECT_TRUE(bake.prunes_by_hemisphere());
  const Config sum = config(BakeTarget::Vertex, true, "reflect-sum");
  MovingObjectBake turning(device, scene, sum.bake, sum.obscurance, sum.render, {{object_named(scene, "box"), Transform()}});
  EXPECT_FALSE(turning.prunes_by_hemisphere());
  run_moves(scene, c, 0.1f);
}

TEST(MovingObjectBake, TwoObjectsMovedInOneUpdate) {
  const Scene scene = cornell_with_box(false);
  EmbreeDevice device;
  const Config c = config(BakeTarget::Patch, false);
  const uint32_t box = object_named(scene, "box"), tall = object_named(scene, "tall_block");
  MovingObjectBake bake(device, scene, c.bake, c.obscurance, c.render, {{box, Transform()}, {tall, Transform()}});
  const Transform a = Transform::translate({0.2f, 0, 0.1f}), b = Transform::translate({-0.1f, 0, 0.05f});
  bake.move(box, Transform::translate({3, 0, 0}));  // overridden by the next move of the same object
  bake.move(box, a);
  bake.move(tall, b);
  const MovingObjectUpdate u = bake.update();
  EXPECT_EQ(u.moved, (std::vector<uint32_t>{std::min(box, tall), std::max(box, tall)}));
  const MovingObjectBake reference(device, scene, c.bake, c.obscurance, c.render, {{box, a}, {tall, b}});
  expect_same_values(bake.values(), reference.values());
  // Only one moves now: the other's elements near it are recomputed from its current place.
  bake.move(box, Transform::translate({0.25f, 0, 0.3f}));
  bake.update();
  const MovingObjectBake reference2(device, scene, c.bake, c.obscurance, c.render,
                                    {{box, Transform::translate({0.25f, 0, 0.3f})}, {tall, b}});
  expect_same_values(bake.values(), reference2.values());
  EXPECT_TRUE(bake.update().recomputed.empty());  // nothing moved
}

TEST(MovingObjectBake, RefusesWhatActsAtAnyDistance) {
  const Scene scene = cornell_with_box(false);
  EmbreeDevice device;
  const uint32_t box = object_named(scene, "box");
  const auto build = [&](const Config& c) { MovingObjectBake(device, scene, c.bake, c.obscurance, c.render, {{box, Transform()}}); };
  Config local = config(BakeTarget::Vertex, true);
  local.obscurance.ambient = "local";
  EXPECT_THROW(build(local), InputError);
  Config vpls = config(BakeTarget::Vertex, true);
  vpls.obscurance.expand_direct = true;
  EXPECT_THROW(build(vpls), InputError);
  Config atlas = config(BakeTarget::Atlas, true);
  EXPECT_THROW(build(atlas), InputError);
  Config ok = config(BakeTarget::Vertex, true);
  ok.obscurance.ambient = "local";
  ok.obscurance.ambient_intensity = Rgb(0.5f);  // an override: nothing is shot
  MovingObjectBake bake(device, scene, ok.bake, ok.obscurance, ok.render, {{box, Transform()}});
  EXPECT_THROW(bake.move(object_named(scene, "floor"), Transform()), InputError);
  EXPECT_THROW(bake.move(box, Transform::translate({INFINITY, 0, 0})), InputError);
}

}  // namespace
}  // namespace obscura
