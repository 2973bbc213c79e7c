// The JSON scene format: a full valid scene, and every kind of bad input naming its key or line.
#include "scene/scene_json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "core/error.h"
#include "scene/scene_loader.h"

namespace obscura {
namespace {

Scene parse(const std::string& text, const std::string& base_dir = "") {
  return parse_scene_json_text(text, "test.json", base_dir);
}

// The message of the InputError that parsing `text` throws, or "(no error)".
std::string error_of(const std::string& text, const std::string& base_dir = "") {
  try {
    parse(text, base_dir);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// A minimal valid scene with `extra` spliced into the top-level object.
std::string scene_with(const std::string& extra) {
  return R"({"version": 1, "objects": [{"box": {"min": [0,0,0], "max": [1,1,1]}}])" +
         (extra.empty() ? "" : ", " + extra) + "}";
}

// One object (JSON text) in a scene with materials red and white.
std::string scene_with_object(const std::string& object) {
  return R"({"version": 1, "materials": {"red": {"color": [0.8, 0.1, 0.1]}, "white": {}}, "objects": [)" + object + "]}";
}

class TempDir {
 public:
  TempDir() {
    path_ = std::filesystem::temp_directory_path() /
            ("obscura_scene_json_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string write(const std::string& name, const std::string& contents) const {
    const auto p = path_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << contents;
    return p.string();
  }
  std::string str() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

const char* kFullScene = R"({
  "version": 1,
  "camera": {"position": [0, 1, -5], "look_at": [0, 1, 0], "up": [0, 1, 0], "fov": 35},
  "materials": {
    "red": {"color": [0.8, 0.1, 0.1]},
    "glass": {"transparent": 0.9, "specular": 0.05, "ior": 1.45, "transmission_color": [0.9, 1, 0.9]},
    "mirror": {"specular": 1, "specular_color": [0.9, 0.9, 0.9], "two_sided": false},
    "mix": {"diffuse": 0.5, "translucent": 0.25, "color": [0.2, 0.3, 0.4]},
    "unused": {}
  },
  "objects": [
    {"name": "floor", "quad": {"corner": [-5, 0, -5], "edge_u": [0, 0, 10], "edge_v": [10, 0, 0]}, "material": "red"},
    {"box": {"min": [-1, 0, -1], "max": [1, 2, 1]}, "material": "glass",
     "transform": {"translate": [0, 0, 2], "rotate": {"angle": 90, "axis": [0, 1, 0]}}},
    {"sphere": {"center": [2, 1, 0], "radius": 0.5, "segments": 16}, "material": "mirror"},
    {"sphere": {"center": [-2, 1, 0], "radius": 0.5}, "material": "mix"}
  ],
  "lights": [
    {"type": "point", "position": [0, 4, 0], "intensity": [10, 10, 10]},
    {"type": "directional", "direction": [0, -2, 0], "irradiance": [1, 0.9, 0.8]},
    {"type": "area", "name": "panel", "quad": {"corner": [-0.5, 3, -0.5], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1]},
     "emission": [5, 5, 5]}
  ],
  "render": {"spp": 64, "anything": {"goes": true}},
  "obscurance": {"falloff": "exponential"}
})";

TEST(SceneJson, FullSceneParses) {
  const Scene s = parse(kFullScene);
  EXPECT_EQ(s.source, "test.json");
  ASSERT_EQ(s.objects.size(), 5u);  // four objects and the area light
  EXPECT_EQ(s.objects[0].name, "floor");
  EXPECT_EQ(s.objects[0].mesh.triangle_count(), 2u);
  EXPECT_EQ(s.objects[1].mesh.triangle_count(), 12u);
  EXPECT_EQ(s.objects[2].mesh.triangle_count(), 2u * 16 * 8 - 2 * 16);
  EXPECT_EQ(s.objects[3].mesh.triangle_count(), 2u * 64 * 32 - 2 * 64);  // default 64 segments
  EXPECT_EQ(s.point_lights.size(), 1u);
  ASSERT_EQ(s.directional_lights.size(), 1u);
  EXPECT_FLOAT_EQ(s.directional_lights[0].direction.y, -1.0f);  // normalised
  EXPECT_FLOAT_EQ(s.directional_lights[0].irradiance.b, 0.8f);
  EXPECT_FLOAT_EQ(s.point_lights[0].intensity.r, 10.0f);

  // Materials: the four referenced ones plus the area light's; "unused" is only warned about.
  ASSERT_EQ(s.materials.size(), 5u);
  const auto material_of = [&](size_t object) -> const Material& { return s.materials[s.objects[object].material]; };
  EXPECT_EQ(material_of(0).name, "red");
  EXPECT_FLOAT_EQ(material_of(0).diffuse, 1.0f);
  EXPECT_FLOAT_EQ(material_of(0).color.g, 0.1f);
  const Material& glass = material_of(1);
  EXPECT_EQ(glass.name, "glass");
  EXPECT_FLOAT_EQ(glass.transparent, 0.9f);
  EXPECT_FLOAT_EQ(glass.specular, 0.05f);
  EXPECT_NEAR(glass.diffuse, 0.05f, 1e-6f);  // 1 - the others
  EXPECT_FLOAT_EQ(glass.ior, 1.45f);
  EXPECT_FLOAT_EQ(glass.transmission_color.r, 0.9f);
  const Material& mirror = material_of(2);
  EXPECT_FLOAT_EQ(mirror.specular, 1.0f);
  EXPECT_FLOAT_EQ(mirror.diffuse, 0.0f);
  EXPECT_FALSE(mirror.two_sided);
  const Material& mix = material_of(3);
  EXPECT_FLOAT_EQ(mix.diffuse, 0.5f);
  EXPECT_FLOAT_EQ(mix.translucent, 0.25f);
  const Material& panel = material_of(4);
  EXPECT_EQ(s.objects[4].name, "panel");
  EXPECT_TRUE(panel.is_emissive());
  EXPECT_FLOAT_EQ(panel.emission.g, 5.0f);
  EXPECT_FALSE(s.warnings.empty());  // "unused"

  ASSERT_TRUE(s.camera.has_value());
  EXPECT_FLOAT_EQ(s.camera->fov_degrees, 35.0f);
  EXPECT_EQ(s.camera->position, Vec3(0, 1, -5));
  EXPECT_EQ(s.camera->look_at, Vec3(0, 1, 0));

  // Rotating the 2 x 2 x 2 box by 90 degrees about y keeps its extent; then it moves by +2 in z.
  const Bounds3 box = s.objects[1].mesh.bounds();
  EXPECT_NEAR(box.lo.z, 1.0f, 1e-5f);
  EXPECT_NEAR(box.hi.z, 3.0f, 1e-5f);
  EXPECT_NEAR(box.hi.y, 2.0f, 1e-5f);

  EXPECT_EQ(s.settings["render"]["spp"], 64);
  EXPECT_EQ(s.settings["render"]["anything"]["goes"], true);
  EXPECT_EQ(s.settings["obscurance"]["falloff"], "exponential");
}

TEST(SceneJson, AreaLightFacesAlongItsQuadNormal) {
  const Scene s = parse(R"({"version": 1, "lights": [{"type": "area", "emission": [1, 1, 1],
      "quad": {"corner": [0, 1, 0], "edge_u": [0, 0, 1], "edge_v": [1, 0, 0]}}]})");
  ASSERT_EQ(s.objects.size(), 1u);
  const TriangleMesh& m = s.objects[0].mesh;
  const Vec3 n = cross(m.positions[m.indices[1]] - m.positions[m.indices[0]], m.positions[m.indices[2]] - m.positions[m.indices[0]]);
  EXPECT_GT(n.y, 0);  // cross(+z, +x) = +y
  EXPECT_NEAR(m.area(), 1.0, 1e-6);
}

TEST(SceneJson, DefaultGreyMaterial) {
  const Scene s = parse(scene_with(""));
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].color, Rgb(0.8f));
  EXPECT_EQ(s.objects[0].material, 0u);
  EXPECT_FALSE(s.camera.has_value());  // load_scene frames such scenes
}

TEST(SceneJson, UnknownKeySuggestsClosest) {
  const std::string e = error_of(R"({"version": 1, "materials": {"red": {"colour": [1, 0, 0]}},
      "objects": [{"box": {"min": [0,0,0], "max": [1,1,1]}, "material": "red"}]})");
  EXPECT_NE(e.find("test.json"), std::string::npos) << e;
  EXPECT_NE(e.find("key /materials/red/colour"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'color'"), std::string::npos) << e;
  EXPECT_NE(e.find("expected one of: color, texture"), std::string::npos) << e;
}

TEST(SceneJson, UnknownKeysEverywhere) {
  EXPECT_NE(error_of(scene_with(R"("cameras": {})")).find("key /cameras"), std::string::npos);
  EXPECT_NE(error_of(scene_with(R"("cameras": {})")).find("did you mean 'camera'"), std::string::npos);
  EXPECT_NE(error_of(scene_with(R"("camera": {"position": [0,0,1], "look-at": [0,0,0]})")).find("key /camera/look-at"),
            std::string::npos);
  EXPECT_NE(error_of(scene_with_object(R"({"box": {"min": [0,0,0], "max": [1,1,1], "centre": [0,0,0]}})"))
                .find("key /objects/0/box/centre"),
            std::string::npos);
  EXPECT_NE(error_of(scene_with_object(R"({"box": {"min": [0,0,0], "max": [1,1,1]}, "materal": "red"})"))
                .find("did you mean 'material'"),
            std::string::npos);
  EXPECT_NE(error_of(scene_with_object(R"({"box": {"min": [0,0,0], "max": [1,1,1]}, "transform": {"translation": [1,0,0]}})"))
                .find("key /objects/0/transform/translation"),
            std::string::npos);
  EXPECT_NE(error_of(scene_with(R"("lights": [{"type": "point", "position": [0,0,0], "intensity": [1,1,1], "power": 3}])"))
                .find("key /lights/0/power"),
            std::string::npos);
}

TEST(SceneJson, Version) {
  const std::string missing = error_of(R"({"objects": []})");
  EXPECT_NE(missing.find("key /version"), std::string::npos) << missing;
  EXPECT_NE(missing.find("missing"), std::string::npos) << missing;
  const std::string two = error_of(R"({"version": 2, "whatever": 1})");
  EXPECT_NE(two.find("key /version"), std::string::npos) << two;
  EXPECT_NE(two.find("unsupported version 2 (this build reads 1)"), std::string::npos) << two;
  EXPECT_NE(error_of(R"({"version": "1"})").find("expected an integer"), std::string::npos);
  EXPECT_NE(error_of(R"({"version": 1.5})").find("expected an integer"), std::string::npos);
  EXPECT_NE(error_of(R"([1, 2])").find("top level"), std::string::npos);
}

TEST(SceneJson, SyntaxErrorReportsLineAndColumn) {
  const std::string text = "{\n  \"version\": 1,\n  \"objects\": [\n    {\"box\": {\"min\": [0,0,0],, \"max\": [1,1,1]}}\n  ]\n}\n";
  try {
    parse(text);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "test.json");
    EXPECT_EQ(e.where(), "line 4, column 29") << e.what();
    EXPECT_NE(std::string(e.what()).find("unexpected ','"), std::string::npos) << e.what();
  }
  EXPECT_NE(error_of("").find("line 1, column 1"), std::string::npos) << error_of("");
  EXPECT_NE(error_of("{\"version\": 1,\n\"objects\": [\n").find("line 3"), std::string::npos) << error_of("{\"version\": 1,\n\"objects\": [\n");
}

TEST(SceneJson, NonFiniteNumbersRejected) {
  // nlohmann refuses to parse 1e999 (it would be infinite): a syntax-level error with a line.
  const std::string e = error_of("{\"version\": 1,\n \"camera\": {\"position\": [0, 0, 1e999], \"look_at\": [0,0,0]}}");
  EXPECT_NE(e.find("line 2"), std::string::npos) << e;
  EXPECT_NE(e.find("finite"), std::string::npos) << e;
}

TEST(SceneJson, DuplicateKeysRejected) {
  const std::string e = error_of(R"({"version": 1, "materials": {"red": {"color": [1,0,0], "color": [0,1,0]}}})");
  EXPECT_NE(e.find("key /materials/red/color"), std::string::npos) << e;
  EXPECT_NE(e.find("duplicate"), std::string::npos) << e;
}

TEST(SceneJson, TypesAndLengths) {
  EXPECT_NE(error_of(scene_with(R"("camera": {"position": [0,0], "look_at": [0,0,0]})")).find("key /camera/position"),
            std::string::npos);
  EXPECT_NE(error_of(scene_with(R"("camera": {"position": [0,0], "look_at": [0,0,0]})")).find("got 2 elements"),
            std::string::npos);
  EXPECT_NE(error_of(scene_with(R"("camera": {"position": [0,"a",1], "look_at": [0,0,0]})")).find("key /camera/position/1"),
            std::string::npos);
  EXPECT_NE(error_of(scene_with(R"("camera": {"position": [0,0,1]})")).find("key /camera/look_at"), std::string::npos);
  EXPECT_NE(error_of(scene_with(R"("objects": {})")).find("duplicate"), std::string::npos);
  EXPECT_NE(error_of(R"({"version": 1, "objects": {}})").find("key /objects"), std::string::npos);
  EXPECT_NE(error_of(R"({"version": 1, "objects": [{"box": {"min": [0,0,0], "max": [1,1,1]}, "name": 3}]})").find("key /objects/0/name"),
            std::string::npos);
  EXPECT_NE(error_of(scene_with(R"("materials": {"m": {"two_sided": 1}})")).find("key /materials/m/two_sided"),
            std::string::npos);
  EXPECT_NE(error_of(scene_with(R"("render": [1])")).find("key /render"), std::string::npos);
}

TEST(SceneJson, ValueRanges) {
  const auto material_error = [](const std::string& body) {
    return error_of(scene_with(R"("materials": {"m": )" + body + "}"));
  };
  EXPECT_NE(material_error(R"({"color": [0.5, -0.1, 0.5]})").find("key /materials/m/color/1"), std::string::npos);
  EXPECT_NE(material_error(R"({"emission": [-1, 0, 0]})").find("key /materials/m/emission/0"), std::string::npos);
  EXPECT_NE(material_error(R"({"specular": 1.5})").find("key /materials/m/specular"), std::string::npos);
  EXPECT_NE(material_error(R"({"diffuse": -0.5})").find("key /materials/m/diffuse"), std::string::npos);
  const std::string sum = material_error(R"({"diffuse": 0.6, "specular": 0.3, "transparent": 0.2})");
  EXPECT_NE(sum.find("key /materials/m"), std::string::npos) << sum;
  EXPECT_NE(sum.find("sum to 1.1"), std::string::npos) << sum;
  EXPECT_EQ(material_error(R"({"diffuse": 0.5, "specular": 0.5})"), "(no error)");
  EXPECT_EQ(material_error(R"({"diffuse": 0.7, "specular": 0.3000001})"), "(no error)");  // within 1e-6
  EXPECT_NE(material_error(R"({"glossy": 1.5})").find("key /materials/m/glossy"), std::string::npos);
  EXPECT_NE(material_error(R"({"glossy": "yes"})").find("key /materials/m/glossy"), std::string::npos);
  EXPECT_NE(material_error(R"({"glossy_exponent": 0})").find("key /materials/m/glossy_exponent"), std::string::npos);
  EXPECT_NE(material_error(R"({"glossy_exponent": -3})").find("key /materials/m/glossy_exponent"), std::string::npos);
  EXPECT_NE(material_error(R"({"glossy_exponent": 1e7})").find("key /materials/m/glossy_exponent"), std::string::npos);
  EXPECT_NE(material_error(R"({"glossy_color": [0.5, -0.1, 0.5]})").find("key /materials/m/glossy_color/1"),
            std::string::npos);
  EXPECT_NE(material_error(R"({"glossy_colour": [0.5, 0.5, 0.5]})").find("glossy_colour"), std::string::npos);
  const std::string glossy_sum = material_error(R"({"diffuse": 0.5, "glossy": 0.6})");
  EXPECT_NE(glossy_sum.find("sum to 1.1"), std::string::npos) << glossy_sum;
  EXPECT_EQ(material_error(R"({"diffuse": 0.5, "glossy": 0.5, "glossy_exponent": 40, "glossy_color": [0.9, 0.9, 0.9]})"),
            "(no error)");
  EXPECT_NE(material_error(R"({"ior": 0})").find("key /materials/m/ior"), std::string::npos);
  EXPECT_NE(material_error(R"({"ior": -1.5})").find("key /materials/m/ior"), std::string::npos);

  EXPECT_NE(error_of(scene_with(R"("camera": {"position": [0,0,1], "look_at": [0,0,0], "fov": 180})")).find("key /camera/fov"),
            std::string::npos);
  EXPECT_NE(error_of(scene_with(R"("camera": {"position": [0,0,1], "look_at": [0,0,0], "fov": 0})")).find("key /camera/fov"),
            std::string::npos);
  EXPECT_NE(error_of(scene_with(R"("camera": {"position": [0,0,1], "look_at": [0,0,1]})")).find("key /camera/look_at"),
            std::string::npos);
  EXPECT_NE(error_of(scene_with(R"("camera": {"position": [0,0,1], "look_at": [0,0,0], "up": [0,0,2]})")).find("key /camera/up"),
            std::string::npos);

  EXPECT_NE(error_of(scene_with_object(R"({"sphere": {"center": [0,0,0], "radius": 0}})")).find("key /objects/0/sphere/radius"),
            std::string::npos);
  EXPECT_NE(error_of(scene_with_object(R"({"sphere": {"center": [0,0,0], "radius": 1, "segments": 2.5}})")).find("key /objects/0/sphere/segments"),
            std::string::npos);
  const std::string quad = error_of(scene_with_object(R"({"quad": {"corner": [0,0,0], "edge_u": [0,0,0], "edge_v": [1,0,0]}})"));
  EXPECT_NE(quad.find("key /objects/0/quad"), std::string::npos) << quad;
  EXPECT_NE(quad.find("zero-area quad"), std::string::npos) << quad;
  EXPECT_NE(error_of(scene_with_object(R"({"quad": {"corner": [0,0,0], "edge_u": [1,0,0], "edge_v": [2,0,0]}})")).find("zero-area quad"),
            std::string::npos);
  EXPECT_NE(error_of(scene_with_object(R"({"box": {"min": [0,0,0], "max": [1,0,1]}})")).find("key /objects/0/box/max"),
            std::string::npos);
  EXPECT_NE(error_of(scene_with(R"("lights": [{"type": "directional", "direction": [0,0,0], "irradiance": [1,1,1]}])"))
                .find("key /lights/0/direction"),
            std::string::npos);
  EXPECT_NE(error_of(scene_with(R"("lights": [{"type": "spot"}])")).find("key /lights/0/type"), std::string::npos);
  EXPECT_NE(error_of(scene_with(R"("lights": [{"position": [0,0,0]}])")).find("key /lights/0/type"), std::string::npos);
}

// Inner obscurances (6.2.3) and alpha cut-outs: the new material keys, and their errors.
TEST(SceneJson, GlossyKeysReadIntoTheMaterial) {
  const Scene s = parse(
      R"({"version": 1, "materials": {"g": {"glossy": 0.7, "glossy_color": [0.9, 0.8, 0.7], "glossy_exponent": 35}},
          "objects": [{"box": {"min": [0,0,0], "max": [1,1,1]}, "material": "g"}]})");
  const Material& m = s.materials[s.objects[0].material];
  EXPECT_FLOAT_EQ(m.glossy, 0.7f);
  EXPECT_FLOAT_EQ(m.diffuse, 0.3f) << "diffuse defaults to what the other lobes leave";
  EXPECT_FLOAT_EQ(m.glossy_color.g, 0.8f);
  EXPECT_FLOAT_EQ(m.glossy_exponent, 35.0f);
  EXPECT_FALSE(m.is_purely_diffuse());
  EXPECT_FLOAT_EQ(m.lobe_fractions().glossy, 0.7f);
}

TEST(SceneJson, TranslucencyAndAlphaKeys) {
  const auto material_error = [](const std::string& body) {
    return error_of(R"({"version": 1, "materials": {"m": )" + body +
                    R"(}, "objects": [{"box": {"min": [0,0,0], "max": [1,1,1]}, "material": "m"}]})");
  };
  const std::string wax = R"({"version": 1, "materials": {"wax": {"translucent": 0.8, "inner_dmax": 0.1, "absorption": [1, 0.8, 0.5]}},
    "objects": [{"box": {"min": [0,0,0], "max": [1,1,1]}, "material": "wax"}]})";
  const Scene s = parse(wax);
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_FLOAT_EQ(s.materials[0].inner_dmax, 0.1f);
  EXPECT_EQ(s.materials[0].absorption, Rgb(1, 0.8f, 0.5f));
  EXPECT_TRUE(s.materials[0].has_inner_obscurance());
  EXPECT_FALSE(s.materials[0].is_alpha_cut());
  EXPECT_NE(material_error(R"({"inner_dmax": 0.1})").find("key /materials/m/inner_dmax"), std::string::npos);
  EXPECT_NE(material_error(R"({"translucent": 1, "inner_dmax": 0})").find("key /materials/m/inner_dmax"), std::string::npos);
  EXPECT_NE(material_error(R"({"absorption": [1, -1, 1]})").find("key /materials/m/absorption/1"), std::string::npos);
  EXPECT_NE(material_error(R"({"alpha_cutoff": 0.5})").find("key /materials/m/alpha_cutoff"), std::string::npos);
  const std::string missing = material_error(R"({"alpha": "nowhere.png"})");
  EXPECT_NE(missing.find("key /materials/m/alpha"), std::string::npos) << missing;
  EXPECT_NE(missing.find("not found"), std::string::npos) << missing;
  EXPECT_NE(material_error(R"({"alpha_cutof": 0.5})").find("did you mean 'alpha_cutoff'"), std::string::npos);
  EXPECT_NE(material_error(R"({"alpha_mode": "blend"})").find("key /materials/m/alpha_mode"), std::string::npos);
  EXPECT_NE(material_error(R"({"alpha_mod": "blend"})").find("did you mean 'alpha_mode'"), std::string::npos);
  // The leaf translucency factor: optional, in [0, 1], not with inner obscurances.
  const std::string leaf = R"({"version": 1, "materials": {"leaf": {"diffuse": 0.7, "translucent": 0.3, "translucency": 0.6}},
    "objects": [{"box": {"min": [0,0,0], "max": [1,1,1]}, "material": "leaf"}]})";
  const Scene l = parse(leaf);
  ASSERT_TRUE(l.materials[0].translucency.has_value());
  EXPECT_FLOAT_EQ(*l.materials[0].translucency, 0.6f);
  EXPECT_FLOAT_EQ(l.materials[0].back_obscurance_factor(), 0.6f);
  EXPECT_FALSE(s.materials[0].translucency.has_value());
  EXPECT_FLOAT_EQ(s.materials[0].back_obscurance_factor(), 0.8f);  // unset: the translucent fraction
  EXPECT_NE(material_error(R"({"translucency": 1.5})").find("key /materials/m/translucency"), std::string::npos);
  EXPECT_NE(material_error(R"({"translucency": -0.1})").find("key /materials/m/translucency"), std::string::npos);
  EXPECT_NE(material_error(R"({"translucency": "much"})").find("key /materials/m/translucency"), std::string::npos);
  EXPECT_NE(material_error(R"({"translucent": 1, "inner_dmax": 0.1, "translucency": 0.5})").find("key /materials/m/translucency"),
            std::string::npos);
  EXPECT_NE(material_error(R"({"translucensy": 0.5})").find("did you mean 'translucency'"), std::string::npos);
}

TEST(SceneJson, ObjectKinds) {
  const std::string none = error_of(scene_with_object(R"({"name": "nothing"})"));
  EXPECT_NE(none.find("key /objects/0"), std::string::npos) << none;
  EXPECT_NE(none.find("mesh, quad, box, sphere"), std::string::npos) << none;
  const std::string two = error_of(scene_with_object(
      R"({"box": {"min": [0,0,0], "max": [1,1,1]}, "sphere": {"center": [0,0,0], "radius": 1}})"));
  EXPECT_NE(two.find("both 'box' and 'sphere'"), std::string::npos) << two;
}

TEST(SceneJson, UnknownMaterialListsKnownOnes) {
  const std::string e = error_of(scene_with_object(R"({"box": {"min": [0,0,0], "max": [1,1,1]}, "material": "rde"})"));
  EXPECT_NE(e.find("key /objects/0/material"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown material 'rde'"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'red'"), std::string::npos) << e;
  EXPECT_NE(e.find("known materials: red, white"), std::string::npos) << e;
}

TEST(SceneJson, EmptySceneHasNoGeometry) {
  try {
    parse(R"({"version": 1, "lights": [{"type": "point", "position": [0,1,0], "intensity": [1,1,1]}]})");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "");
    EXPECT_NE(std::string(e.what()).find("scene has no geometry"), std::string::npos);
  }
  EXPECT_NE(error_of(R"({"version": 1})").find("scene has no geometry"), std::string::npos);
}

TEST(SceneJson, TransformComposition) {
  const auto bounds_of = [](const std::string& transform) {
    return parse(scene_with_object(R"({"box": {"min": [0,0,0], "max": [1,1,1]}, "transform": )" + transform + "}"))
        .objects[0]
        .mesh.bounds();
  };
  // A list applies in order: translate, then scale (the translation is scaled too).
  Bounds3 b = bounds_of(R"([{"translate": [1, 0, 0]}, {"scale": 2}])");
  EXPECT_NEAR(b.lo.x, 2, 1e-6f);
  EXPECT_NEAR(b.hi.x, 4, 1e-6f);
  EXPECT_NEAR(b.hi.y, 2, 1e-6f);
  // One object: scale, then rotate, then translate.
  b = bounds_of(R"({"translate": [1, 0, 0], "scale": [2, 3, 4]})");
  EXPECT_NEAR(b.lo.x, 1, 1e-6f);
  EXPECT_NEAR(b.hi.x, 3, 1e-6f);
  EXPECT_NEAR(b.hi.y, 3, 1e-6f);
  EXPECT_NEAR(b.hi.z, 4, 1e-6f);
  b = bounds_of(R"({"rotate": [{"angle": 90, "axis": [0, 0, 1]}, {"angle": 90, "axis": [1, 0, 0]}], "translate": [0, 0, 5]})");
  // (x,y,z) -> about z: (-y, x, z) -> about x: (-y, -z, x); the unit box goes to [-1,0]x[-1,0]x[0,1], then +5 z.
  EXPECT_NEAR(b.lo.x, -1, 1e-5f);
  EXPECT_NEAR(b.lo.y, -1, 1e-5f);
  EXPECT_NEAR(b.lo.z, 5, 1e-5f);
  EXPECT_NEAR(b.hi.z, 6, 1e-5f);
  b = bounds_of(R"({"matrix": [2, 0, 0, 1,  0, 1, 0, 0,  0, 0, 1, 0,  0, 0, 0, 1]})");
  EXPECT_NEAR(b.lo.x, 1, 1e-6f);
  EXPECT_NEAR(b.hi.x, 3, 1e-6f);
  // A mirroring scale keeps the faces outward (the winding is flipped back).
  const Scene mirrored = parse(scene_with_object(R"({"box": {"min": [0,0,0], "max": [1,1,1]}, "transform": {"scale": [-1, 1, 1]}})"));
  const TriangleMesh& m = mirrored.objects[0].mesh;
  const Vec3 center(-0.5f, 0.5f, 0.5f);
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const Vec3 a = m.positions[m.indices[3 * t]], bb = m.positions[m.indices[3 * t + 1]], c = m.positions[m.indices[3 * t + 2]];
    EXPECT_GT(dot(cross(bb - a, c - a), (a + bb + c) / 3.0f - center), 0) << t;
  }

  const auto transform_error = [](const std::string& transform) {
    return error_of(scene_with_object(R"({"box": {"min": [0,0,0], "max": [1,1,1]}, "transform": )" + transform + "}"));
  };
  EXPECT_NE(transform_error(R"({"scale": 0})").find("key /objects/0/transform/scale"), std::string::npos);
  EXPECT_NE(transform_error(R"({"matrix": [1, 0, 0]})").find("12 or 16"), std::string::npos);
  EXPECT_NE(transform_error(R"({"matrix": [1,0,0,0, 0,1,0,0, 0,0,0,0]})").find("singular"), std::string::npos);
  EXPECT_NE(transform_error(R"({"matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,1,1]})").find("projective"), std::string::npos);
  EXPECT_NE(transform_error(R"({"matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0], "translate": [1,0,0]})").find("cannot be combined"),
            std::string::npos);
  EXPECT_NE(transform_error(R"([{"scale": 1}, {"rotate": {"angle": 10}}])").find("key /objects/0/transform/1/rotate/axis"),
            std::string::npos);
}

TEST(SceneJson, MeshObjects) {
  const TempDir dir;
  dir.write("models/tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\n");
  const std::string missing = error_of(R"({"version": 1, "objects": [{"mesh": "models/nope.obj"}]})", dir.str());
  EXPECT_NE(missing.find("key /objects/0/mesh"), std::string::npos) << missing;
  EXPECT_NE(missing.find("nope.obj"), std::string::npos) << missing;

  const std::string path = dir.write("scene.json", R"({"version": 1, "materials": {"red": {"color": [1, 0, 0]}},
      "objects": [{"name": "tris", "mesh": "models/tri.obj", "material": "red", "transform": {"translate": [0, 5, 0]}}]})");
  const Scene s = parse_scene_json(path);  // relative to the scene file's directory
  EXPECT_EQ(s.source, path);
  ASSERT_GE(s.objects.size(), 1u);
  EXPECT_EQ(s.triangle_count(), 2u);
  EXPECT_EQ(s.objects[0].name, "tris");
  EXPECT_EQ(s.materials[s.objects[0].material].name, "red");
  EXPECT_NEAR(s.bounds().lo.y, 5.0f, 1e-6f);
  EXPECT_NEAR(s.bounds().hi.y, 6.0f, 1e-6f);

  // Without "material" the file's own (or assimp's default) materials are used.
  const Scene own = parse(R"({"version": 1, "objects": [{"mesh": "models/tri.obj"}]})", dir.str());
  EXPECT_EQ(own.triangle_count(), 2u);
  EXPECT_FALSE(own.materials.empty());
  for (const auto& o : own.objects) EXPECT_LT(o.material, own.materials.size());
}

TEST(SceneJson, MissingTextureNamesKey) {
  const TempDir dir;
  const std::string e = error_of(scene_with(R"("materials": {"wood": {"texture": "wood.png"}})"), dir.str());
  EXPECT_NE(e.find("key /materials/wood/texture"), std::string::npos) << e;
  EXPECT_NE(e.find("wood.png"), std::string::npos) << e;
}

TEST(SceneJson, MissingSceneFile) {
  try {
    parse_scene_json("/nonexistent/scene.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/scene.json");
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos);
  }
}

TEST(SceneLoader, DispatchesByName) {
  const Scene cornell = load_scene("builtin:cornell-box");
  EXPECT_EQ(cornell.source, "builtin:cornell-box");
  try {
    load_scene("builtin:nope");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "builtin:nope");
    EXPECT_NE(std::string(e.what()).find("unknown built-in scene (available: cornell-box, furnace, open-plane, kitchen-vase"),
              std::string::npos)
        << e.what();
  }
  try {
    load_scene("/nonexistent/model.obj");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos);
  }

  const TempDir dir;
  const std::string json = dir.write("s.JSON", scene_with(""));
  const Scene from_json = load_scene(json);
  EXPECT_EQ(from_json.source, json);
  ASSERT_TRUE(from_json.camera.has_value());  // framed, since the file places none

  const std::string obj = dir.write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const Scene mesh = load_scene(obj);
  EXPECT_EQ(mesh.source, obj);
  EXPECT_EQ(mesh.triangle_count(), 1u);
  EXPECT_FALSE(mesh.materials.empty());
  ASSERT_EQ(mesh.directional_lights.size(), 1u);
  EXPECT_NEAR(length(mesh.directional_lights[0].direction), 1.0f, 1e-6f);
  EXPECT_LT(mesh.directional_lights[0].direction.y, 0);
  EXPECT_FLOAT_EQ(mesh.directional_lights[0].irradiance.g, 2.0f);
  // Without emitters of its own a bare model gets a fixed ambient light at open points (see
  // scene_loader.cpp), not an IA override: IA then follows the colour-bleeding mode.
  EXPECT_EQ(mesh.settings["obscurance"]["open_ambient"], 0.5);
  EXPECT_FALSE(mesh.settings["obscurance"].contains("ambient_intensity"));
  ASSERT_TRUE(mesh.camera.has_value());
  // The camera sees the whole bounding sphere: distance * sin(fov / 2) >= radius.
  const Bounds3 b = mesh.bounds();
  const float radius = 0.5f * length(b.diagonal());
  const float distance = length(mesh.camera->position - b.center());
  EXPECT_GE(distance * std::sin(0.5f * mesh.camera->fov_degrees * 3.14159265f / 180) + 1e-5f, radius);
  EXPECT_EQ(mesh.camera->look_at, b.center());
}

}  // namespace
}  // namespace obscura
