// Built-in scenes: the measured Cornell box's geometry and orientation, the closed furnace, the plane.
#include "scene/builtin_scenes.h"

#include <gtest/gtest.h>

#include "support/mesh_checks.h"

#include <map>
#include <tuple>

namespace obscura {
namespace {

Vec3 corner(const TriangleMesh& m, size_t t, int k) { return m.positions[m.indices[3 * t + k]]; }
Vec3 winding_normal(const TriangleMesh& m, size_t t) {
  return normalize(cross(corner(m, t, 1) - corner(m, t, 0), corner(m, t, 2) - corner(m, t, 0)));
}
Vec3 triangle_center(const TriangleMesh& m, size_t t) {
  return (corner(m, t, 0) + corner(m, t, 1) + corner(m, t, 2)) / 3.0f;
}

const SceneObject& object_named(const Scene& s, const std::string& name) {
  for (const auto& o : s.objects)
    if (o.name == name) return o;
  ADD_FAILURE() << "no object " << name;
  static const SceneObject none;
  return none;
}

TEST(BuiltinScenes, NamesAllBuild) {
  for (const std::string& name : builtin_scene_names()) {
    const std::optional<Scene> s = make_builtin_scene(name);
    ASSERT_TRUE(s.has_value()) << name;
    EXPECT_EQ(s->source, "builtin:" + name);
    EXPECT_GT(s->triangle_count(), 0u);
    EXPECT_TRUE(s->camera.has_value());
    for (const auto& o : s->objects) EXPECT_LT(o.material, s->materials.size()) << name;
  }
  EXPECT_FALSE(make_builtin_scene("cornell").has_value());
}

TEST(CornellBox, GeometryBoundsAndCounts) {
  const Scene s = *make_builtin_scene("cornell-box");
  // 5 walls, 5 faces per block (published data has no block bottoms), the light: 16 quads.
  EXPECT_EQ(s.triangle_count(), 32u);
  const Bounds3 b = s.bounds();
  EXPECT_NEAR(b.lo.x, 0, 1e-6f);
  EXPECT_NEAR(b.lo.y, 0, 1e-6f);
  EXPECT_NEAR(b.lo.z, 0, 1e-6f);
  EXPECT_NEAR(b.hi.x, 0.556f, 1e-6f);
  EXPECT_NEAR(b.hi.y, 0.5488f, 1e-6f);
  EXPECT_NEAR(b.hi.z, 0.5592f, 1e-6f);
  // Published vertices kept exactly (to float rounding of the metre value).
  EXPECT_EQ(object_named(s, "floor").mesh.positions[0], Vec3(0.5528f, 0, 0));
  EXPECT_EQ(object_named(s, "tall_block").mesh.positions[0], Vec3(0.423f, 0.330f, 0.247f));
}

TEST(CornellBox, WallsFaceInsideBlocksFaceOutside) {
  const Scene s = *make_builtin_scene("cornell-box");
  const Vec3 box_center = s.bounds().center();
  for (const char* wall : {"floor", "ceiling", "back_wall", "red_wall", "green_wall"}) {
    const TriangleMesh& m = object_named(s, wall).mesh;
    ASSERT_EQ(m.triangle_count(), 2u) << wall;
    for (size_t t = 0; t < m.triangle_count(); ++t)
      EXPECT_GT(dot(winding_normal(m, t), box_center - triangle_center(m, t)), 0) << wall << " triangle " << t;
  }
  for (const char* block : {"short_block", "tall_block"}) {
    const TriangleMesh& m = object_named(s, block).mesh;
    ASSERT_EQ(m.triangle_count(), 10u) << block;
    const Vec3 block_center = m.bounds().center();
    for (size_t t = 0; t < m.triangle_count(); ++t)
      EXPECT_GT(dot(winding_normal(m, t), triangle_center(m, t) - block_center), 0) << block << " triangle " << t;
  }
  // Red on the left of the camera's view (x ~ 0.55), green on the right (x = 0).
  EXPECT_GT(object_named(s, "red_wall").mesh.bounds().lo.x, 0.549f);
  EXPECT_EQ(object_named(s, "green_wall").mesh.bounds().hi.x, 0.0f);
}

TEST(CornellBox, MaterialsLightAndCamera) {
  const Scene s = *make_builtin_scene("cornell-box");
  const auto material = [&](const char* object) -> const Material& { return s.materials[object_named(s, object).material]; };
  EXPECT_EQ(material("floor").color, Rgb(0.725f, 0.71f, 0.68f));
  EXPECT_EQ(material("red_wall").color, Rgb(0.63f, 0.065f, 0.05f));
  EXPECT_EQ(material("green_wall").color, Rgb(0.14f, 0.45f, 0.091f));
  const Material& light = material("light");
  EXPECT_EQ(light.name, "light");
  EXPECT_EQ(light.emission, Rgb(17, 12, 4));
  size_t emissive = 0;
  for (const auto& o : s.objects) emissive += s.materials[o.material].is_emissive();
  EXPECT_EQ(emissive, 1u);

  const TriangleMesh& lamp = object_named(s, "light").mesh;
  EXPECT_NEAR(lamp.area(), 0.130 * 0.105, 1e-8);
  for (size_t t = 0; t < lamp.triangle_count(); ++t) EXPECT_NEAR(winding_normal(lamp, t).y, -1.0f, 1e-6f);
  const Bounds3 lb = lamp.bounds();
  EXPECT_NEAR(lb.lo.y, 0.5487f, 1e-6f);
  EXPECT_NEAR(lb.hi.y, 0.5487f, 1e-6f);
  EXPECT_NEAR(lb.lo.x, 0.213f, 1e-6f);
  EXPECT_NEAR(lb.hi.x, 0.343f, 1e-6f);
  EXPECT_NEAR(lb.lo.z, 0.227f, 1e-6f);
  EXPECT_NEAR(lb.hi.z, 0.332f, 1e-6f);

  ASSERT_TRUE(s.camera.has_value());
  EXPECT_EQ(s.camera->position, Vec3(0.278f, 0.273f, -0.800f));
  EXPECT_EQ(s.camera->look_at, Vec3(0.278f, 0.273f, 0.0f));
  EXPECT_EQ(s.camera->up, Vec3(0, 1, 0));
  EXPECT_FLOAT_EQ(s.camera->fov_degrees, 39.3f);
}

using obscura::testing::is_watertight;

TEST(Furnace, ClosedUniformEnclosureFacingInwards) {
  const Scene s = *make_builtin_scene("furnace");
  ASSERT_EQ(s.objects.size(), 1u);
  const TriangleMesh& m = s.objects[0].mesh;
  EXPECT_EQ(m.triangle_count(), 2u * 64 * 32 - 2 * 64);
  EXPECT_TRUE(is_watertight(m));
  for (size_t t = 0; t < m.triangle_count(); ++t) EXPECT_LT(dot(winding_normal(m, t), triangle_center(m, t)), 0);
  const Material& mat = s.materials[s.objects[0].material];
  EXPECT_EQ(mat.color, Rgb(0.5f));
  EXPECT_FLOAT_EQ(mat.diffuse, 1.0f);
  EXPECT_EQ(mat.emission, Rgb(1.0f));
  EXPECT_EQ(s.camera->position, Vec3(0, 0, 0));
  EXPECT_TRUE(s.point_lights.empty());
  EXPECT_TRUE(s.directional_lights.empty());
}

TEST(OpenPlane, FacesUpLitFromAbove) {
  const Scene s = *make_builtin_scene("open-plane");
  ASSERT_EQ(s.objects.size(), 1u);
  const TriangleMesh& m = s.objects[0].mesh;
  EXPECT_DOUBLE_EQ(m.area(), 400.0);
  for (size_t t = 0; t < m.triangle_count(); ++t) EXPECT_FLOAT_EQ(winding_normal(m, t).y, 1.0f);
  EXPECT_EQ(m.bounds().lo, Vec3(-10, 0, -10));
  EXPECT_EQ(s.materials[s.objects[0].material].color, Rgb(0.5f));
  ASSERT_EQ(s.directional_lights.size(), 1u);
  EXPECT_LT(s.directional_lights[0].direction.y, 0);
  EXPECT_GT(s.camera->position.y, 0);
  EXPECT_LT(s.camera->look_at.y, s.camera->position.y);
}

}  // namespace
}  // namespace obscura
