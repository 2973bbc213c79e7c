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

// The demonstration scenes: the vase is a closed solid facing out in every variant, the variants
// differ only in the vase's material, and the aimed lamp faces the red wall.
TEST(DemoScenes, VaseClosedAndVariantsDiffer) {
  const char* variants[] = {"kitchen-vase", "kitchen-vase-mirror", "kitchen-vase-glass", "kitchen-vase-wax",
                            "kitchen-vase-mixed"};
  for (const char* name : variants) {
    const Scene s = *make_builtin_scene(name);
    const SceneObject& vase = object_named(s, "vase");
    EXPECT_TRUE(is_watertight(vase.mesh)) << name;
    double volume = 0;
    const TriangleMesh& m = vase.mesh;
    const Vec3 c = m.bounds().center();
    for (size_t t = 0; t < m.triangle_count(); ++t)
      volume += dot(m.positions[m.indices[3 * t]] - c, cross(m.positions[m.indices[3 * t + 1]] - c,
                                                          m.positions[m.indices[3 * t + 2]] - c)) / 6.0;
    EXPECT_GT(volume, 0) << name << ": faces out";
    EXPECT_LT(volume, 0.5 * (m.bounds().diagonal().x * m.bounds().diagonal().y * m.bounds().diagonal().z)) << "hollow";
  }
  const Scene mirror = *make_builtin_scene("kitchen-vase-mirror");
  EXPECT_EQ(mirror.materials[object_named(mirror, "vase").material].specular, 1.0f);
  const Scene wax = *make_builtin_scene("kitchen-vase-wax");
  EXPECT_TRUE(wax.materials[object_named(wax, "vase").material].has_inner_obscurance());
  const Scene mixed = *make_builtin_scene("kitchen-vase-mixed");
  const Material& mm = mixed.materials[object_named(mixed, "vase").material];
  EXPECT_GT(mm.diffuse * mm.specular * mm.transparent * mm.translucent, 0.0f);
  EXPECT_FALSE(make_builtin_scene("kitchen-vase-marble").has_value());
}

TEST(DemoScenes, PlantLeavesAreAlphaCutAndAimedLampFacesRedWall) {
  const Scene plant = *make_builtin_scene("plant");
  const Material& leaf = plant.materials[object_named(plant, "leaves").material];
  ASSERT_TRUE(leaf.is_alpha_cut());
  EXPECT_LT(leaf.alpha_texture->alpha({0.02f, 0.5f}), 0.5f) << "outside the leaf outline";
  EXPECT_GT(leaf.alpha_texture->alpha({0.5f, 0.5f}), 0.5f) << "on the midrib";
  const Scene aimed = *make_builtin_scene("cornell-aimed");
  const TriangleMesh& lamp = object_named(aimed, "light").mesh;
  const Vec3 n = normalize(cross(lamp.positions[1] - lamp.positions[0], lamp.positions[2] - lamp.positions[0]));
  EXPECT_GT(n.x, 0.99f) << "towards the red wall at x = 0.55";
  EXPECT_GT(lamp.bounds().lo.x, 0.4f);
}

}  // namespace
}  // namespace obscura
