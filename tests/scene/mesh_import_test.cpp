#include "scene/mesh_import.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "core/error.h"
#include "support/base64.h"
#include "support/scratch_dir_test.h"

namespace obscura {
namespace {

namespace fs = std::filesystem;

class MeshImportTest : public obscura::testing::ScratchDirTest {
 protected:
  MeshImportTest() : ScratchDirTest("mesh_import") {}

  static bool has_warning(const Scene& s, const std::string& part) {
    for (const auto& line : s.warnings.summary())
      if (line.find(part) != std::string::npos) return true;
    return false;
  }
  static std::string warnings_text(const Scene& s) {
    std::string all;
    for (const auto& line : s.warnings.summary()) all += line + "\n";
    return all;
  }

};

const char* const kQuadObj =
    "mtllib quad.mtl\r\n"
    "o floor\r\n"
    "v 0 0 0\r\nv 1 0 0\r\nv 1 0 1\r\nv 0 0 1\r\n"
    "usemtl red_paint\r\n"
    "f -4 -1 -2 -3\r\n";
const char* const kQuadMtl = "newmtl red_paint\r\nKd 0.63 0.065 0.05\r\n";

using obscura::testing::base64;

// A 2x2 24-bit BMP: red, green (top row), blue, white (bottom row).
std::vector<uint8_t> tiny_bmp() {
  std::vector<uint8_t> b(70, 0);
  const auto put32 = [&](size_t at, uint32_t v) {
    for (int i = 0; i < 4; ++i) b[at + i] = uint8_t(v >> (8 * i));
  };
  b[0] = 'B', b[1] = 'M';
  put32(2, 70), put32(10, 54), put32(14, 40), put32(18, 2), put32(22, 2);
  b[26] = 1, b[28] = 24;
  put32(34, 16);
  const uint8_t rows[2][6] = {{255, 0, 0, 255, 255, 255}, {0, 0, 255, 0, 255, 0}};  // BGR, bottom row first
  for (int r = 0; r < 2; ++r) std::memcpy(&b[54 + 8 * r], rows[r], 6);
  return b;
}

std::string as_string(const std::vector<uint8_t>& bytes) { return std::string(bytes.begin(), bytes.end()); }

TEST_F(MeshImportTest, ObjQuadWithCrlfAndNegativeIndices) {
  write("quad.mtl", kQuadMtl);
  Scene scene;
  ASSERT_EQ(import_mesh_file(write("quad.obj", kQuadObj), {}, scene), 1u);
  ASSERT_EQ(scene.objects.size(), 1u);
  EXPECT_EQ(scene.objects[0].name, "floor");
  EXPECT_EQ(scene.objects[0].mesh.triangle_count(), 2u);
  EXPECT_NEAR(scene.objects[0].mesh.area(), 1.0, 1e-6);
  EXPECT_TRUE(scene.objects[0].mesh.normals.empty());  // none in the file, none invented
  ASSERT_EQ(scene.materials.size(), 1u);
  EXPECT_EQ(scene.objects[0].material, 0u);
  EXPECT_EQ(scene.materials[0].name, "red_paint");
  EXPECT_NEAR(scene.materials[0].color.r, 0.63f, 1e-6);
  EXPECT_NEAR(scene.materials[0].color.g, 0.065f, 1e-6);
  EXPECT_NEAR(scene.materials[0].color.b, 0.05f, 1e-6);
  EXPECT_TRUE(scene.warnings.empty()) << warnings_text(scene);
}

TEST_F(MeshImportTest, MaterialsAppendAfterExistingOnesAndDedupe) {
  write("two.mtl", "newmtl a\nKd 1 0 0\nnewmtl b\nKd 0 1 0\nKe 2 3 4\nnewmtl glass\nKd 0 0 0\nd 0\n");
  const std::string obj = write("two.obj",
                                "mtllib two.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                                "o one\nusemtl a\nf 1 2 3\n"
                                "o two\nusemtl b\nf 1 2 4\n"
                                "o three\nusemtl a\nf 1 3 4\n"
                                "o four\nusemtl glass\nf 2 3 4\n");
  Scene scene;
  scene.add_material(Material{});
  EXPECT_EQ(import_mesh_file(obj, {}, scene), 4u);
  ASSERT_EQ(scene.materials.size(), 4u);  // the existing one, a, b, glass
  std::map<std::string, uint32_t> by_object;
  for (const auto& o : scene.objects) by_object[o.name] = o.material;
  EXPECT_EQ(by_object["one"], by_object["three"]);
  EXPECT_NE(by_object["one"], by_object["two"]);
  const Material& a = scene.materials[by_object["one"]];
  const Material& b = scene.materials[by_object["two"]];
  const Material& glass = scene.materials[by_object["four"]];
  EXPECT_EQ(a.name, "a");
  EXPECT_EQ(a.color, Rgb(1, 0, 0));
  EXPECT_FALSE(a.is_emissive());
  EXPECT_EQ(b.emission, Rgb(2, 3, 4));
  EXPECT_EQ(glass.transparent, 1.0f);
  EXPECT_EQ(glass.diffuse, 0.0f);
  EXPECT_FLOAT_EQ(glass.ior, 1.5f);
}

TEST_F(MeshImportTest, AsciiPlyTetrahedron) {
  const std::string ply = write("tet.ply",
                                "ply\nformat ascii 1.0\nelement vertex 4\n"
                                "property float x\nproperty float y\nproperty float z\n"
                                "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
                                "0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                                "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  Scene scene;
  EXPECT_EQ(import_mesh_file(ply, {}, scene), 1u);
  EXPECT_EQ(scene.triangle_count(), 4u);
  EXPECT_NEAR(scene.objects[0].mesh.area(), 1.5 + std::sqrt(3.0) / 2, 1e-5);
  const Bounds3 b = scene.bounds();
  EXPECT_EQ(b.lo, Vec3(0, 0, 0));
  EXPECT_EQ(b.hi, Vec3(1, 1, 1));
  EXPECT_EQ(scene.materials.size(), 1u);
}

TEST_F(MeshImportTest, GltfEmbeddedBufferBaseColourNodeTransformAndUvs) {
  const float positions[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const float uvs[6] = {0, 0, 1, 0, 0, 0.25f};
  std::vector<uint8_t> buffer(sizeof positions + sizeof uvs);
  std::memcpy(buffer.data(), positions, sizeof positions);
  std::memcpy(buffer.data() + sizeof positions, uvs, sizeof uvs);
  const std::string json = R"({
  "asset": {"version": "2.0"},
  "scene": 0,
  "scenes": [{"nodes": [0]}],
  "nodes": [{"name": "moved", "mesh": 0, "translation": [0, 0, 5]}],
  "meshes": [{"name": "tri", "primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "material": 0}]}],
  "materials": [{"name": "blue", "pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.4, 0.6, 1.0]}}],
  "buffers": [{"byteLength": 60, "uri": "data:application/octet-stream;base64,)" +
                           base64(buffer) + R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 24}],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
    {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"}
  ]
})";
  Scene scene;
  ASSERT_EQ(import_mesh_file(write("tri.gltf", json), {}, scene), 1u);
  const TriangleMesh& mesh = scene.objects[0].mesh;
  EXPECT_EQ(scene.objects[0].name, "tri");
  EXPECT_EQ(mesh.triangle_count(), 1u);
  EXPECT_EQ(scene.bounds().lo, Vec3(0, 0, 5));  // node translation applied
  EXPECT_EQ(scene.bounds().hi, Vec3(1, 1, 5));
  ASSERT_EQ(scene.materials.size(), 1u);
  EXPECT_EQ(scene.materials[0].name, "blue");
  EXPECT_NEAR(scene.materials[0].color.r, 0.2f, 1e-6);
  EXPECT_NEAR(scene.materials[0].color.g, 0.4f, 1e-6);
  EXPECT_NEAR(scene.materials[0].color.b, 0.6f, 1e-6);
  EXPECT_EQ(scene.materials[0].diffuse, 1.0f);
  // glTF puts v = 0 at the top of the image; assimp flips to the OBJ convention (v = 0 at the
  // bottom) that Texture::lookup uses, so the importer passes the result through unchanged.
  ASSERT_EQ(mesh.uvs.size(), mesh.positions.size());
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const Vec3 p = mesh.positions[i];
    const float file_v = p.y == 1 ? 0.25f : 0.0f;
    EXPECT_FLOAT_EQ(mesh.uvs[i].x, p.x == 1 ? 1.0f : 0.0f);
    EXPECT_FLOAT_EQ(mesh.uvs[i].y, 1 - file_v);
  }
}

TEST_F(MeshImportTest, BinaryPlyWithNormals) {
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
      "property float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const float vertices[18] = {0, 0, 0, 0, 0, 1, 2, 0, 0, 0, 0, 1, 0, 2, 0, 0, 0, 1};
  ply.append(reinterpret_cast<const char*>(vertices), sizeof vertices);
  const uint8_t count = 3;
  const int32_t face[3] = {0, 1, 2};
  ply.append(reinterpret_cast<const char*>(&count), 1);
  ply.append(reinterpret_cast<const char*>(face), sizeof face);
  Scene scene;
  EXPECT_EQ(import_mesh_file(write("tri.ply", ply), {}, scene), 1u);
  const TriangleMesh& mesh = scene.objects[0].mesh;
  EXPECT_EQ(mesh.triangle_count(), 1u);
  EXPECT_NEAR(mesh.area(), 2.0, 1e-6);
  ASSERT_EQ(mesh.normals.size(), mesh.positions.size());  // file normals kept
  EXPECT_EQ(mesh.normals[0], Vec3(0, 0, 1));
}

TEST_F(MeshImportTest, ObjTextureLoadedOncePerFile) {
  write("checker.bmp", as_string(tiny_bmp()));
  write("tex.mtl", "newmtl a\nKd 1 1 1\nmap_Kd checker.bmp\nnewmtl b\nKd 0.5 0.5 0.5\nmap_Kd ./checker.bmp\n");
  const std::string obj = write("tex.obj",
                                "mtllib tex.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\nvt 1 0\nvt 0 1\n"
                                "o one\nusemtl a\nf 1/1 2/2 3/3\no two\nusemtl b\nf 1/1 2/2 4/3\n");
  Scene scene;
  EXPECT_EQ(import_mesh_file(obj, {}, scene), 2u);
  ASSERT_EQ(scene.materials.size(), 2u);
  ASSERT_TRUE(scene.materials[0].color_texture);
  EXPECT_EQ(scene.materials[0].color_texture->width(), 2);
  EXPECT_EQ(scene.materials[0].color_texture->height(), 2);
  EXPECT_EQ(scene.materials[0].color_texture, scene.materials[1].color_texture);
  EXPECT_TRUE(scene.warnings.empty()) << warnings_text(scene);
}

// OBJ map_d without an alpha channel: the grey level is the coverage. The BMP's bottom-right texel is
// white (coverage 1); red, green and blue have a grey level of 1/3.
TEST_F(MeshImportTest, ObjMapDBecomesAnAlphaCutout) {
  write("mask.bmp", as_string(tiny_bmp()));
  write("leaf.mtl", "newmtl leaf\nKd 0.2 0.6 0.1\nmap_d mask.bmp\n");
  const std::string obj = write("leaf.obj", "mtllib leaf.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                            "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl leaf\nf 1/1 2/2 3/3 4/4\n");
  Scene scene;
  import_mesh_file(obj, {}, scene);
  ASSERT_EQ(scene.materials.size(), 1u);
  const Material& m = scene.materials[0];
  ASSERT_TRUE(m.alpha_texture);
  EXPECT_NEAR(m.alpha_texture->alpha({0.75f, 0.25f}), 1.0f, 1e-3);
  EXPECT_NEAR(m.alpha_texture->alpha({0.25f, 0.75f}), 1.0f / 3, 2e-3);
  EXPECT_FLOAT_EQ(m.alpha_cutoff, 0.5f);
  EXPECT_EQ(m.transparent, 0.0f) << "map_d alone is a cut-out, not glass";
}

// A material without map_d or MASK has no cut-out.
TEST_F(MeshImportTest, NoAlphaCutoutByDefault) {
  write("quad.mtl", kQuadMtl);
  Scene scene;
  import_mesh_file(write("quad.obj", kQuadObj), {}, scene);
  ASSERT_EQ(scene.materials.size(), 1u);
  EXPECT_FALSE(scene.materials[0].alpha_texture);
}

TEST_F(MeshImportTest, WindowsStyleTexturePathsResolved) {
  fs::create_directories(dir_ / "maps");
  write("maps/wood.bmp", as_string(tiny_bmp()));
  write("stone.bmp", as_string(tiny_bmp()));
  write("win.mtl", "newmtl a\nmap_Kd maps\\wood.bmp\nnewmtl b\nmap_Kd C:\\Users\\artist\\stone.bmp\n");
  const std::string obj = write("win.obj",
                                "mtllib win.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                                "o one\nusemtl a\nf 1 2 3\no two\nusemtl b\nf 1 2 4\n");
  Scene scene;
  EXPECT_EQ(import_mesh_file(obj, {}, scene), 2u);
  ASSERT_EQ(scene.materials.size(), 2u);
  EXPECT_TRUE(scene.materials[0].color_texture) << warnings_text(scene);
  EXPECT_TRUE(scene.materials[1].color_texture) << warnings_text(scene);
  EXPECT_NE(scene.materials[0].color_texture, scene.materials[1].color_texture);
}

TEST_F(MeshImportTest, GltfEmbeddedImageDecoded) {
  const float positions[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::vector<uint8_t> buffer(sizeof positions);
  std::memcpy(buffer.data(), positions, sizeof positions);
  const std::string json = R"({
  "asset": {"version": "2.0"},
  "scene": 0,
  "scenes": [{"nodes": [0, 1]}],
  "nodes": [{"mesh": 0}, {"mesh": 0, "matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 3,0,0,1]}],
  "meshes": [{"name": "tri", "primitives": [{"attributes": {"POSITION": 0}, "material": 0}]}],
  "materials": [{"name": "painted", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
  "textures": [{"source": 0}],
  "images": [{"uri": "data:image/bmp;base64,)" +
                           base64(tiny_bmp()) + R"("}],
  "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,)" +
                           base64(buffer) + R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}]
})";
  Scene scene;
  // One mesh placed by two nodes: two objects (copies), one material.
  ASSERT_EQ(import_mesh_file(write("painted.gltf", json), {}, scene), 2u);
  EXPECT_EQ(scene.bounds().hi, Vec3(4, 1, 0));
  ASSERT_EQ(scene.materials.size(), 1u);
  EXPECT_EQ(scene.objects[0].material, scene.objects[1].material);
  ASSERT_TRUE(scene.materials[0].color_texture) << warnings_text(scene);
  EXPECT_EQ(scene.materials[0].color_texture->width(), 2);
  EXPECT_TRUE(scene.warnings.empty()) << warnings_text(scene);
}

// A 2x2 32-bit BMP with alpha: opaque red top-left and white bottom-right, the others alpha 0.
std::vector<uint8_t> tiny_bmp_rgba() {
  std::vector<uint8_t> b(70, 0);
  const auto put32 = [&](size_t at, uint32_t v) {
    for (int i = 0; i < 4; ++i) b[at + i] = uint8_t(v >> (8 * i));
  };
  b[0] = 'B', b[1] = 'M';
  put32(2, 70), put32(10, 54), put32(14, 40), put32(18, 2), put32(22, 2);
  b[26] = 1, b[28] = 32;
  put32(34, 16);
  const uint8_t rows[2][8] = {{255, 0, 0, 0, 255, 255, 255, 255}, {0, 0, 255, 255, 0, 255, 0, 0}};  // BGRA, bottom first
  for (int r = 0; r < 2; ++r) std::memcpy(&b[54 + 8 * r], rows[r], 8);
  return b;
}

TEST_F(MeshImportTest, GltfAlphaMaskUsesBaseColourAlphaAndCutoff) {
  const float positions[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::vector<uint8_t> buffer(sizeof positions);
  std::memcpy(buffer.data(), positions, sizeof positions);
  const std::string json = R"({
  "asset": {"version": "2.0"},
  "scene": 0,
  "scenes": [{"nodes": [0]}],
  "nodes": [{"mesh": 0}],
  "meshes": [{"name": "leaf", "primitives": [{"attributes": {"POSITION": 0}, "material": 0}]}],
  "materials": [{"name": "leaf", "alphaMode": "MASK", "alphaCutoff": 0.3,
                 "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
  "textures": [{"source": 0}],
  "images": [{"uri": "data:image/bmp;base64,)" +
                           base64(tiny_bmp_rgba()) + R"("}],
  "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,)" +
                           base64(buffer) + R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}]
})";
  Scene scene;
  import_mesh_file(write("leaf.gltf", json), {}, scene);
  ASSERT_EQ(scene.materials.size(), 1u);
  const Material& m = scene.materials[0];
  ASSERT_TRUE(m.color_texture) << warnings_text(scene);
  ASSERT_TRUE(m.color_texture->has_alpha());
  EXPECT_EQ(m.alpha_texture, m.color_texture);
  EXPECT_FLOAT_EQ(m.alpha_cutoff, 0.3f);
  // The same material without MASK (OPAQUE, the default) is no cut-out.
  std::string opaque = json;
  opaque.replace(opaque.find(R"("alphaMode": "MASK", )"), std::string(R"("alphaMode": "MASK", )").size(), "");
  Scene scene2;
  import_mesh_file(write("opaque.gltf", opaque), {}, scene2);
  EXPECT_FALSE(scene2.materials.at(0).alpha_texture);
}

// glTF BLEND: the coverage is the base colour factor's alpha times the texture's alpha, and rays
// pass with probability 1 - coverage; MASK also takes the factor; OPAQUE ignores both.
TEST_F(MeshImportTest, GltfAlphaBlendIsStochasticCoverage) {
  const float positions[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::vector<uint8_t> buffer(sizeof positions);
  std::memcpy(buffer.data(), positions, sizeof positions);
  const auto gltf = [&](const std::string& material) {
    return R"({
  "asset": {"version": "2.0"},
  "scene": 0,
  "scenes": [{"nodes": [0]}],
  "nodes": [{"mesh": 0}],
  "meshes": [{"name": "pane", "primitives": [{"attributes": {"POSITION": 0}, "material": 0}]}],
  "materials": [)" + material + R"(],
  "textures": [{"source": 0}],
  "images": [{"uri": "data:image/bmp;base64,)" +
           base64(tiny_bmp_rgba()) + R"("}],
  "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,)" +
           base64(buffer) + R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}]
})";
  };
  const auto import = [&](const std::string& name, const std::string& material) {
    Scene scene;
    import_mesh_file(write(name, gltf(material)), {}, scene);
    EXPECT_EQ(scene.materials.size(), 1u) << name;
    return scene.materials.at(0);
  };
  const Material constant = import("constant.gltf", R"({"name": "pane", "alphaMode": "BLEND",
      "pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.4, 0.6, 0.25]}})");
  EXPECT_EQ(constant.alpha_mode, Material::AlphaMode::kBlend);
  EXPECT_FLOAT_EQ(constant.alpha_factor, 0.25f);
  EXPECT_FALSE(constant.alpha_texture);
  EXPECT_TRUE(constant.is_alpha_cut());
  const Material textured = import("textured.gltf", R"({"name": "pane", "alphaMode": "BLEND",
      "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "baseColorFactor": [1, 1, 1, 0.5]}})");
  EXPECT_EQ(textured.alpha_mode, Material::AlphaMode::kBlend);
  EXPECT_FLOAT_EQ(textured.alpha_factor, 0.5f);
  ASSERT_TRUE(textured.alpha_texture);
  EXPECT_EQ(textured.alpha_texture, textured.color_texture);
  const Material mask = import("mask.gltf", R"({"name": "pane", "alphaMode": "MASK",
      "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 0.25]}})");
  EXPECT_EQ(mask.alpha_mode, Material::AlphaMode::kMask);
  EXPECT_FLOAT_EQ(mask.alpha_factor, 0.25f);
  EXPECT_TRUE(mask.is_alpha_cut());
  const Material opaque = import("opaque.gltf", R"({"name": "pane",
      "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 0.25]}})");
  EXPECT_FALSE(opaque.is_alpha_cut());
}

// The image's top-left texel is red. glTF puts uv (0, 0) at the top-left of the image, OBJ at the
// bottom-left; after import both must look up red where the file says "top-left".
TEST_F(MeshImportTest, UvOrientationMatchesTextureLookupForObjAndGltf) {
  write("checker.bmp", as_string(tiny_bmp()));
  write("tex.mtl", "newmtl a\nKd 1 1 1\nmap_Kd checker.bmp\n");
  const std::string obj = write("tex.obj",
                                "mtllib tex.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                "vt 0.25 0.75\nvt 0.75 0.75\nvt 0.25 0.25\nusemtl a\nf 1/1 2/2 3/3\n");
  const float positions[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const float uvs[6] = {0.25f, 0.25f, 0.75f, 0.25f, 0.25f, 0.75f};
  std::vector<uint8_t> buffer(sizeof positions + sizeof uvs);
  std::memcpy(buffer.data(), positions, sizeof positions);
  std::memcpy(buffer.data() + sizeof positions, uvs, sizeof uvs);
  const std::string gltf = write("tex.gltf", R"({
  "asset": {"version": "2.0"},
  "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "material": 0}]}],
  "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
  "textures": [{"source": 0}], "images": [{"uri": "checker.bmp"}],
  "buffers": [{"byteLength": 60, "uri": "data:application/octet-stream;base64,)" +
                                                 base64(buffer) + R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 24}],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
    {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"}
  ]
})");
  for (const std::string& file : {obj, gltf}) {
    Scene scene;
    ASSERT_EQ(import_mesh_file(file, {}, scene), 1u) << file;
    const TriangleMesh& mesh = scene.objects[0].mesh;
    const Material& m = scene.materials[scene.objects[0].material];
    ASSERT_TRUE(m.color_texture) << file << "\n" << warnings_text(scene);
    ASSERT_EQ(mesh.uvs.size(), mesh.positions.size()) << file;
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
      const Vec3 p = mesh.positions[i];
      // vertex 0 -> top-left (red), vertex 1 -> top-right (green), vertex 2 -> bottom-left (blue)
      const Rgb expected = p.x == 1 ? Rgb(0, 1, 0) : (p.y == 1 ? Rgb(0, 0, 1) : Rgb(1, 0, 0));
      const Rgb got = m.color_texture->lookup(mesh.uvs[i]);
      EXPECT_NEAR(got.r, expected.r, 1e-3) << file << " vertex " << i;
      EXPECT_NEAR(got.g, expected.g, 1e-3) << file << " vertex " << i;
      EXPECT_NEAR(got.b, expected.b, 1e-3) << file << " vertex " << i;
    }
  }
}

TEST_F(MeshImportTest, PointsAndLinesSkippedWithWarning) {
  const std::string obj = write("mixed.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\np 4\nl 1 4\n");
  Scene scene;
  EXPECT_EQ(import_mesh_file(obj, {}, scene), 1u);
  EXPECT_EQ(scene.triangle_count(), 1u);
  EXPECT_TRUE(has_warning(scene, "2 point and line primitives skipped")) << warnings_text(scene);
}

TEST_F(MeshImportTest, GltfEmissionMetalAndTransmission) {
  const float positions[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::vector<uint8_t> buffer(sizeof positions);
  std::memcpy(buffer.data(), positions, sizeof positions);
  std::string json = R"({
  "asset": {"version": "2.0"},
  "extensionsUsed": ["KHR_materials_emissive_strength", "KHR_materials_transmission"],
  "scene": 0, "scenes": [{"nodes": [0, 1, 2]}],
  "nodes": [{"name": "lamp", "mesh": 0}, {"name": "chrome", "mesh": 1}, {"name": "glass", "mesh": 2}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "material": 0}]},
             {"primitives": [{"attributes": {"POSITION": 0}, "material": 1}]},
             {"primitives": [{"attributes": {"POSITION": 0}, "material": 2}]}],
  "materials": [
    {"name": "lamp", "emissiveFactor": [1, 0.5, 0.25], "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 4}}},
    {"name": "chrome", "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.8, 0.7, 1], "metallicFactor": 1, "roughnessFactor": 0.05}},
    {"name": "glass", "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1}}}],
  "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,)" +
                     base64(buffer) + R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}]
})";
  Scene scene;
  ASSERT_EQ(import_mesh_file(write("mats.gltf", json), {}, scene), 3u);
  std::map<std::string, const Material*> by_name;
  for (const auto& m : scene.materials) by_name[m.name] = &m;
  ASSERT_TRUE(by_name.count("lamp") && by_name.count("chrome") && by_name.count("glass"));
  EXPECT_EQ(by_name["lamp"]->emission, Rgb(4, 2, 1));
  const Material& chrome = *by_name["chrome"];
  EXPECT_FLOAT_EQ(chrome.specular, 1.0f);
  EXPECT_FLOAT_EQ(chrome.diffuse, 0.0f);
  EXPECT_NEAR(chrome.specular_color.g, 0.8f, 1e-6);
  EXPECT_EQ(by_name["glass"]->transparent, 1.0f);
  EXPECT_FALSE(by_name["glass"]->is_emissive());
}

TEST_F(MeshImportTest, MissingTextureWarnsAndKeepsColour) {
  write("tex.mtl", "newmtl wood\nKd 0.5 0.5 0.5\nmap_Kd textures/nowhere.png\n");
  const std::string obj = write("tex.obj",
                                "mtllib tex.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
                                "usemtl wood\nf 1/1 2/2 3/3\n");
  Scene scene;
  EXPECT_EQ(import_mesh_file(obj, {}, scene), 1u);
  ASSERT_EQ(scene.materials.size(), 1u);
  EXPECT_FALSE(scene.materials[0].color_texture);
  EXPECT_EQ(scene.materials[0].color, Rgb(0.5f));
  EXPECT_TRUE(has_warning(scene, "textures not found")) << warnings_text(scene);
  EXPECT_TRUE(has_warning(scene, "nowhere.png")) << warnings_text(scene);
  EXPECT_EQ(scene.objects[0].mesh.uvs.size(), 3u);
}

TEST_F(MeshImportTest, OutOfRangeFaceIndexIsRejectedNamingTheFile) {
  // assimp 5.2's OBJ reader rejects the whole file rather than dropping the face.
  const std::string obj = write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n");
  Scene scene;
  try {
    import_mesh_file(obj, {}, scene);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), obj);
    EXPECT_NE(std::string(e.what()).find("index"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(scene.objects.empty());
  EXPECT_TRUE(scene.materials.empty());
}

TEST_F(MeshImportTest, NanVertexAndDegenerateTriangleSkippedWithOneWarningEach) {
  const std::string obj = write("dirty.obj",
                                "v 0 0 0\nv 1 0 0\nv 0 1 0\nv nan 0 0\nv 2 0 0\n"
                                "f 1 2 3\n"    // good
                                "f 1 4 3\n"    // NaN vertex
                                "f 1 2 5\n");  // collinear: zero area
  Scene scene;
  EXPECT_EQ(import_mesh_file(obj, {}, scene), 1u);
  EXPECT_EQ(scene.triangle_count(), 1u);
  const auto lines = scene.warnings.summary();
  EXPECT_EQ(lines.size(), 2u) << warnings_text(scene);
  EXPECT_TRUE(has_warning(scene, "1 triangles with NaN/Inf vertices skipped")) << warnings_text(scene);
  EXPECT_TRUE(has_warning(scene, "1 degenerate (zero-area) triangles skipped")) << warnings_text(scene);
  EXPECT_TRUE(has_warning(scene, "dirty.obj mesh '")) << warnings_text(scene);
}

TEST_F(MeshImportTest, MissingFileNamesThePath) {
  const std::string path = (dir_ / "absent.obj").string();
  Scene scene;
  try {
    import_mesh_file(path, {}, scene);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find("cannot open file"), std::string::npos) << e.what();
  }
}

TEST_F(MeshImportTest, CorruptFileIsAnInputError) {
  const std::string path = write("broken.glb", "glTF this is not a binary glTF file at all");
  Scene scene;
  try {
    import_mesh_file(path, {}, scene);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
  }
}

TEST_F(MeshImportTest, FileWithoutTrianglesIsAnError) {
  for (const char* text : {"", "# only a comment\n", "v 0 0 0\nv 1 0 0\nl 1 2\n"}) {
    const std::string path = write("empty.obj", text);
    Scene scene;
    try {
      import_mesh_file(path, {}, scene);
      FAIL() << "expected InputError for '" << text << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_NE(std::string(e.what()).find("no triangles"), std::string::npos) << e.what();
    }
  }
}

TEST_F(MeshImportTest, TransformApplied) {
  write("quad.mtl", kQuadMtl);
  MeshImportOptions options;
  options.transform = Transform::translate({10, 20, 30}) * Transform::scale({2, 2, 2});
  Scene scene;
  import_mesh_file(write("quad.obj", kQuadObj), options, scene);
  const Bounds3 b = scene.bounds();
  EXPECT_EQ(b.lo, Vec3(10, 20, 30));
  EXPECT_EQ(b.hi, Vec3(12, 20, 32));
  EXPECT_NEAR(scene.objects[0].mesh.area(), 4.0, 1e-5);
}

TEST_F(MeshImportTest, MaterialOverrideUsedAndFileMaterialsNotAdded) {
  write("quad.mtl", kQuadMtl);
  Scene scene;
  scene.add_material(Material{});
  scene.add_material(Material{});
  MeshImportOptions options;
  options.material_override = 1;
  import_mesh_file(write("quad.obj", kQuadObj), options, scene);
  EXPECT_EQ(scene.materials.size(), 2u);
  ASSERT_EQ(scene.objects.size(), 1u);
  EXPECT_EQ(scene.objects[0].material, 1u);
}

}  // namespace
}  // namespace obscura
