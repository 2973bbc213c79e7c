// Checkpoint fingerprints: a resumed bake must refuse a checkpoint made for a scene or settings
// that give other values, whatever was edited, and say what changed.
#include "bake/bake_checkpoint.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "bake/bake_elements.h"
#include "core/error.h"
#include "image/image.h"
#include "image/image_io.h"
#include "scene/scene_json.h"
#include "support/scratch_dir_test.h"

namespace obscura {
namespace {

namespace fs = std::filesystem;

class Fingerprint : public obscura::testing::ScratchDirTest {
 protected:
  Fingerprint() : ScratchDirTest("fingerprint") {}
  void SetUp() override {
    ScratchDirTest::SetUp();
    // Two textures of one size that differ in one texel, and one with alpha.
    for (const char* name : {"a.png", "b.png"}) {
      Image image(4, 4);
      ImageLayer& layer = image.add_layer("rgb");
      for (Rgb& p : layer.pixels) p = Rgb(0.5f);
      if (name[0] == 'b') layer.pixels[5] = Rgb(0.25f);
      write_png((dir_ / name).string(), image, "rgb");
    }
  }

  // A floor under a glass block, with the glass material's JSON and the floor's transform.
  Scene scene(const std::string& glass, const std::string& floor_transform = "{\"translate\": [0, 0, 0]}") const {
    const std::string text = R"({"version": 1,
      "materials": {"white": {"color": [0.8, 0.8, 0.8], "texture": "a.png"}, "glass": )" +
                             glass + R"(},
      "objects": [
        {"name": "floor", "quad": {"corner": [-1, 0, 1], "edge_u": [2, 0, 0], "edge_v": [0, 0, -2]},
         "material": "white", "transform": )" +
                             floor_transform + R"(},
        {"name": "block", "box": {"min": [-0.2, 0.1, -0.2], "max": [0.2, 0.5, 0.2]}, "material": "glass"}],
      "lights": [{"type": "point", "position": [0, 2, 0], "intensity": [1, 1, 1]}]})";
    return parse_scene_json_text(text, "test.json", dir_.string());
  }
  static BakeFingerprint fingerprint(const Scene& s, const nlohmann::json& settings = {{"bake", {{"rays", 64}}}}) {
    BakeSettings bake;
    Warnings warnings;
    return bake_fingerprint(s, settings, make_bake_elements(s, bake, warnings));
  }
};

constexpr const char* kGlass = R"({"color": [0.9, 0.9, 0.9], "transparent": 1, "diffuse": 0, "ior": 1.5)";

// Every material field the scene format has: an edit of any one changes the fingerprint, and
// the difference names the material and the field.
TEST_F(Fingerprint, EveryMaterialFieldCountsAndIsNamed) {
  const BakeFingerprint base = fingerprint(scene(std::string(kGlass) + "}"));
  const struct {
    const char* key;
    const char* glass;  // the whole material
  } edits[] = {
      {"translucent", R"({"color": [0.9, 0.9, 0.9], "translucent": 1, "diffuse": 0, "ior": 1.5})"},
      {"ior", R"({"color": [0.9, 0.9, 0.9], "transparent": 1, "diffuse": 0, "ior": 1.33})"},
      {"color", R"({"color": [0.9, 0.9, 0.8], "transparent": 1, "diffuse": 0, "ior": 1.5})"},
      {"diffuse", R"({"color": [0.9, 0.9, 0.9], "transparent": 0.9, "diffuse": 0.1, "ior": 1.5})"},
      {"specular", R"({"color": [0.9, 0.9, 0.9], "transparent": 0.9, "specular": 0.1, "diffuse": 0, "ior": 1.5})"},
      {"transmission_color", R"({"color": [0.9, 0.9, 0.9], "transparent": 1, "diffuse": 0, "ior": 1.5,
                                 "transmission_color": [0.5, 1, 1]})"},
      {"specular_color", R"({"color": [0.9, 0.9, 0.9], "transparent": 1, "diffuse": 0, "ior": 1.5,
                             "specular_color": [0.5, 1, 1]})"},
      {"two_sided", R"({"color": [0.9, 0.9, 0.9], "transparent": 1, "diffuse": 0, "ior": 1.5, "two_sided": false})"},
      {"emission", R"({"color": [0.9, 0.9, 0.9], "transparent": 1, "diffuse": 0, "ior": 1.5, "emission": [1, 0, 0]})"},
      {"absorption", R"({"color": [0.9, 0.9, 0.9], "transparent": 1, "diffuse": 0, "ior": 1.5,
                         "absorption": [0.5, 0.5, 0.5]})"},
      {"texture", R"({"color": [0.9, 0.9, 0.9], "transparent": 1, "diffuse": 0, "ior": 1.5, "texture": "a.png"})"},
  };
  for (const auto& e : edits) {
    const BakeFingerprint edited = fingerprint(scene(e.glass));
    EXPECT_NE(base.digest(), edited.digest()) << e.key;
    const std::string what = fingerprint_differences(base.parts, edited.parts);
    EXPECT_NE(what.find("material 'glass' field '" + std::string(e.key) + "'"), std::string::npos)
        << e.key << ": " << what;
  }

  // Fields that need others: inner obscurances and the leaf translucency of a translucent glass.
  const std::string translucent = R"({"color": [0.9, 0.9, 0.9], "translucent": 1, "diffuse": 0)";
  const BakeFingerprint leaf = fingerprint(scene(translucent + "}"));
  for (const auto& [key, extra] :
       {std::pair{"inner_dmax", R"(, "inner_dmax": 0.1})"}, std::pair{"translucency", R"(, "translucency": 0.5})"}}) {
    const std::string what = fingerprint_differences(leaf.parts, fingerprint(scene(translucent + extra)).parts);
    EXPECT_EQ(what, "material 'glass' field '" + std::string(key) + "' differs");
  }
}

// Texture contents, not only their names: the same file name with other texels differs.
TEST_F(Fingerprint, TextureContentsCount) {
  const BakeFingerprint before = fingerprint(scene(std::string(kGlass) + "}"));
  fs::copy_file(dir_ / "b.png", dir_ / "a.png", fs::copy_options::overwrite_existing);
  const std::string what = fingerprint_differences(before.parts, fingerprint(scene(std::string(kGlass) + "}")).parts);
  EXPECT_EQ(what, "material 'white' field 'texture' differs");
}

// The fingerprint takes its fields from the reader's table: the keys a material may have are
// exactly the fields it names (and alpha_factor, which only importers set).
TEST_F(Fingerprint, MaterialFieldsAreTheReadersKeys) {
  std::string keys;
  for (const MaterialFieldValue& f : material_field_values(Material{}))
    if (f.key != "alpha_factor") keys += (keys.empty() ? "" : ", ") + f.key;
  try {
    scene(R"({"colour": [1, 1, 1]})");
    FAIL() << "an unknown key must be refused";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("expected one of: " + keys), std::string::npos) << message;
  }
}

TEST_F(Fingerprint, SettingsGeometryAndLightsAreNamed) {
  const std::string glass = std::string(kGlass) + "}";
  const BakeFingerprint base = fingerprint(scene(glass));
  EXPECT_EQ(fingerprint_differences(base.parts, fingerprint(scene(glass), {{"bake", {{"rays", 128}}}}).parts),
            "setting 'bake.rays' differs");
  EXPECT_EQ(
      fingerprint_differences(base.parts, fingerprint(scene(glass), {{"bake", {{"rays", 64}, {"ao", true}}}}).parts),
      "setting 'bake.ao' is new");
  // A transform moves the floor: its geometry, and so its bake elements, differ.
  const std::string moved =
      fingerprint_differences(base.parts, fingerprint(scene(glass, R"({"translate": [0, 0.01, 0]})")).parts);
  EXPECT_EQ(moved, "object 'floor' geometry differs; bake elements (points, normals, texels) differs") << moved;
  // Lights change only IA unless they set Rave (light shooting).
  Scene brighter = scene(glass);
  brighter.point_lights[0].intensity = Rgb(2.0f);
  EXPECT_EQ(fingerprint_differences(base.parts, fingerprint(brighter).parts), "");
  const nlohmann::json lightshot = {{"bake", {{"rays", 64}}}, {"obscurance", {{"ambient", "lightshot"}}}};
  EXPECT_EQ(fingerprint_differences(fingerprint(scene(glass), lightshot).parts, fingerprint(brighter, lightshot).parts),
            "lights differs");
}

// The refusal when resuming: the checkpoint keeps the parts, and the message names the edit.
TEST_F(Fingerprint, ResumeAfterAnEditIsRefusedNamingIt) {
  const BakeFingerprint before = fingerprint(scene(std::string(kGlass) + "}"));
  const BakeFingerprint after =
      fingerprint(scene(R"({"color": [0.9, 0.9, 0.9], "translucent": 1, "diffuse": 0, "ior": 1.5})"));
  const std::string path = (dir_ / "bake.ckpt").string();
  BakeCheckpoint saved;
  saved.fingerprint = before.digest();
  saved.parts = before.parts;
  saved.chunk_size = 4;
  saved.done = {1, 0, 1};
  BakeValues values;
  values.resize(10, false);
  save_checkpoint(path, saved, values);

  BakeCheckpoint same = saved;
  EXPECT_NO_THROW(load_checkpoint(path, same, values));
  BakeCheckpoint edited = saved;
  edited.fingerprint = after.digest();
  edited.parts = after.parts;
  try {
    load_checkpoint(path, edited, values);
    FAIL() << "a checkpoint of another scene was accepted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(
        message.find("material 'glass' field 'transparent' differs; material 'glass' field 'translucent' differs"),
        std::string::npos)
        << message;
    EXPECT_NE(message.find(path), std::string::npos) << message;
  }
}

TEST_F(Fingerprint, OtherFormatVersionsAreRefusedByName) {
  const std::string path = (dir_ / "old.ckpt").string();
  std::ofstream(path, std::ios::binary) << std::string("obscura-bake-1\n\0", 16) << std::string(64, '\0');
  BakeCheckpoint checkpoint;
  BakeValues values;
  try {
    load_checkpoint(path, checkpoint, values);
    FAIL() << "a version 1 checkpoint was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("format version '1'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace obscura
