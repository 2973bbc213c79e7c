// glTF 2.0 node animations through the mesh importer: a translating (and STEP-scaling) node with a
// rotating child lands where the hand computation says between keys, alone or under a JSON
// object's transform and track; bad keys are errors naming the file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "core/error.h"
#include "scene/scene_at_frame.h"
#include "scene/scene_loader.h"
#include "support/base64.h"
#include "support/scratch_dir_test.h"

namespace obscura {
namespace {

using obscura::testing::base64;

// Node "mover" (translation (0,0,0) -> (2,0,0) LINEAR and scale 1 -> 3 by `scale_mode`, over 1 s)
// with a child "spinner" at (0,0,1) turning 0 -> 90 degrees about y (LINEAR); the spinner holds the
// triangle (1,0,0), (0,1,0), (0,0,0). `first_x` is the mover's first translation key's x.
std::string animated_gltf(const std::string& scale_mode, float first_x = 0) {
  const float s45 = float(std::sqrt(0.5));
  std::vector<float> f = {1, 0, 0, 0, 1, 0, 0, 0, 0,  // positions
                          0, 1,                       // times
                          first_x, 0, 0, 2, 0, 0,     // mover translation
                          0, 0, 0, 1, 0, s45, 0, s45};  // spinner rotation
  if (scale_mode == "CUBICSPLINE")  // in-tangent, value, out-tangent per key
    f.insert(f.end(), {0, 0, 0, 1, 1, 1, 0, 0, 0, 0, 0, 0, 3, 3, 3, 0, 0, 0});
  else
    f.insert(f.end(), {1, 1, 1, 3, 3, 3});
  std::vector<uint8_t> buffer(f.size() * 4);
  std::memcpy(buffer.data(), f.data(), buffer.size());
  const size_t scale_bytes = scale_mode == "CUBICSPLINE" ? 72 : 24;
  return R"({
  "asset": {"version": "2.0"},
  "scene": 0,
  "scenes": [{"nodes": [0]}],
  "nodes": [{"name": "mover", "children": [1]}, {"name": "spinner", "mesh": 0, "translation": [0, 0, 1]}],
  "meshes": [{"name": "tri", "primitives": [{"attributes": {"POSITION": 0}}]}],
  "buffers": [{"byteLength": )" + std::to_string(buffer.size()) +
         R"(, "uri": "data:application/octet-stream;base64,)" + base64(buffer) + R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 8},
                  {"buffer": 0, "byteOffset": 44, "byteLength": 24}, {"buffer": 0, "byteOffset": 68, "byteLength": 32},
                  {"buffer": 0, "byteOffset": 100, "byteLength": )" + std::to_string(scale_bytes) + R"(}],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
    {"bufferView": 1, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]},
    {"bufferView": 2, "componentType": 5126, "count": 2, "type": "VEC3"},
    {"bufferView": 3, "componentType": 5126, "count": 2, "type": "VEC4"},
    {"bufferView": 4, "componentType": 5126, "count": )" + std::to_string(scale_mode == "CUBICSPLINE" ? 6 : 2) +
         R"(, "type": "VEC3"}],
  "animations": [{"channels": [
      {"sampler": 0, "target": {"node": 0, "path": "translation"}},
      {"sampler": 1, "target": {"node": 0, "path": "scale"}},
      {"sampler": 2, "target": {"node": 1, "path": "rotation"}}],
    "samplers": [{"input": 1, "output": 2}, {"input": 1, "output": 4, "interpolation": ")" + scale_mode + R"("},
                 {"input": 1, "output": 3}]}]
})";
}

class GltfAnimation : public testing::ScratchDirTest {
 protected:
  GltfAnimation() : ScratchDirTest("gltf_animation") {}
};

// Every vertex of `mesh` is within 1e-5 of one of `expected`, and the other way round.
void expect_vertices(const TriangleMesh& mesh, const std::vector<Vec3>& expected) {
  ASSERT_EQ(mesh.positions.size(), expected.size());
  for (const Vec3& e : expected) {
    float best = std::numeric_limits<float>::infinity();
    for (const Vec3& p : mesh.positions) best = std::min(best, length(p - e));
    EXPECT_LT(best, 1e-5f) << "no vertex at (" << e.x << ", " << e.y << ", " << e.z << ")";
  }
}

TEST_F(GltfAnimation, ParentTranslationStepScaleAndChildRotationBetweenKeys) {
  const Scene s = load_scene(write("toy.gltf", animated_gltf("STEP")));
  ASSERT_TRUE(s.animation);
  EXPECT_EQ(s.animation->fps, 24);
  EXPECT_EQ(s.animation->first_frame, 0);
  EXPECT_EQ(s.animation->last_frame, 24);  // the 1 s clip at 24 fps
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_TRUE(s.animation->moves(0));
  expect_vertices(s.objects[0].mesh, {{1, 0, 1}, {0, 1, 1}, {0, 0, 1}});  // rest: the nodes' own transforms
  // Frame 12 = 0.5 s: mover at (1, 0, 0), scale still 1 (STEP holds the first key), spinner
  // turned 45 degrees: (1,0,0) -> (c, 0, -c) + (0,0,1) + (1,0,0).
  const float c = float(std::sqrt(0.5));
  expect_vertices(scene_at_frame(s, 12).objects[0].mesh, {{1 + c, 0, 1 - c}, {1, 1, 1}, {1, 0, 1}});
  // Just before the last key the STEP scale is still 1: the triangle's height (y of (0,1,0)) is 1.
  EXPECT_NEAR(scene_at_frame(s, 23.9).objects[0].mesh.bounds().hi.y, 1, 1e-6);
  // Frame 24: scale 3 and a quarter turn: (1,0,0) -> (0,0,-1) + (0,0,1) -> 0, x3, + (2,0,0).
  expect_vertices(scene_at_frame(s, 24).objects[0].mesh, {{2, 0, 0}, {2, 3, 3}, {2, 0, 3}});
}

TEST_F(GltfAnimation, JsonTransformAndTrackActAboveTheFilesNodes) {
  write("toy.gltf", animated_gltf("STEP"));
  // At 48 fps the clip's 0.5 s is frame 24; the JSON track replaces the translation (0, 0, 5) of
  // the object's transform, above the file's own nodes.
  const std::string scene = write("scene.json", R"({"version": 1,
    "objects": [{"name": "toy", "mesh": "toy.gltf", "transform": {"translate": [0, 0, 5]}}],
    "animation": {"fps": 48, "frames": [0, 48], "tracks": [
      {"object": "toy", "translate": {"times": [0, 48], "values": [[0, 0, 5], [0, 10, 5]]}}]}})");
  const Scene s = load_scene(scene);
  ASSERT_TRUE(s.animation);
  expect_vertices(s.objects[0].mesh, {{1, 0, 6}, {0, 1, 6}, {0, 0, 6}});
  const float c = float(std::sqrt(0.5));
  expect_vertices(scene_at_frame(s, 24).objects[0].mesh, {{1 + c, 5, 6 - c}, {1, 6, 6}, {1, 5, 6}});
  // Frozen bounds cover the JSON track's climb to y = 10 plus the scaled child at the end.
  EXPECT_NEAR(s.animation_bounds->hi.y, 13, 1e-4);
}

TEST_F(GltfAnimation, CubicSplineKeysAreReadLinearlyWithAWarning) {
  const Scene s = load_scene(write("cubic.gltf", animated_gltf("CUBICSPLINE")));
  bool warned = false;
  for (const std::string& line : s.warnings.summary()) warned = warned || line.find("CUBICSPLINE") != std::string::npos;
  EXPECT_TRUE(warned);
  // The values (not the tangents) as linear keys: scale 2 halfway.
  const float c = float(std::sqrt(0.5));
  expect_vertices(scene_at_frame(s, 12).objects[0].mesh, {{1 + 2 * c, 0, 2 - 2 * c}, {1, 2, 2}, {1, 0, 2}});
}

TEST_F(GltfAnimation, NonFiniteKeyIsAnErrorNamingTheFile) {
  const std::string file = write("nan.gltf", animated_gltf("LINEAR", std::numeric_limits<float>::quiet_NaN()));
  try {
    load_scene(file);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("nan.gltf"), std::string::npos) << m;
    EXPECT_NE(m.find("node 'mover', translation key 0: value is not finite"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace obscura
