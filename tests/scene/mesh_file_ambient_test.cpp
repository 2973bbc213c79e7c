// The fixed ambient of mesh files (issue 10 item 3): the same light at an open point in both
// colour-bleeding modes, replaced by light shooting when asked, and the one IA that info, render
// and bake all report.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "render/render_job.h"
#include "render/settings.h"
#include "scene/scene_loader.h"
#include "support/scratch_dir_test.h"
#include "support/command.h"

namespace obscura {
namespace {

namespace fs = std::filesystem;
using testing::run_obscura;

class MeshFileAmbientTest : public obscura::testing::ScratchDirTest {
 protected:
  MeshFileAmbientTest() : ScratchDirTest("mesh_ambient") {}


  // A dark (R = 0.1) unit square in the xz plane: nothing above it, so every obscurance ray from
  // it is open, W is Rave with colour bleeding and 1 without, with no Monte Carlo error.
  std::string dark_square() {
    write("dark.mtl", "newmtl dark\nKd 0.1 0.1 0.1\n");
    return write("dark.obj", "mtllib dark.mtl\no square\nv 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\nusemtl dark\nf 1 4 3 2\n");
  }

  static nlohmann::json read_json(const std::string& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
  }

};

// The scene's obscurance block as the commands read it (cli/scene_setup.cpp).
ObscuranceSettings obscurance_of(const Scene& scene) {
  ObscuranceSettings o;
  if (scene.settings.contains("obscurance")) read_settings(scene.settings["obscurance"], "/obscurance", scene.source, o);
  return o;
}

TEST_F(MeshFileAmbientTest, OpenPointGetsTheSameIndirectLightInBothColourBleedingModes) {
  const Scene scene = load_scene(dark_square());
  EmbreeDevice device;
  const RayScene ray_scene(device, scene);
  RenderSettings render;
  render.width = render.height = 16;
  render.spp = 1;
  Image images[2];
  for (int cb = 0; cb < 2; ++cb) {
    ObscuranceSettings o = obscurance_of(scene);
    o.color_bleeding = cb == 1;
    o.rays = 4;
    images[cb] = render_image(ray_scene, *scene.camera, render, o, nullptr).image;
  }
  const ImageLayer *off = images[0].find("indirect"), *on = images[1].find("indirect");
  ASSERT_TRUE(off && on);
  // Every lit pixel: R(P) x 0.5, the light the mesh file's open ambient promises, in both modes
  // (float sums of four equal ray values: a few ulps).
  size_t lit = 0;
  float worst_off = 0, lowest_ratio = 1, highest_ratio = 1;
  for (size_t i = 0; i < off->pixels.size(); ++i) {
    if (off->pixels[i].r == 0) continue;  // the background
    ++lit;
    worst_off = std::max(worst_off, std::fabs(off->pixels[i].r - 0.1f * 0.5f));
    lowest_ratio = std::min(lowest_ratio, on->pixels[i].r / off->pixels[i].r);
    highest_ratio = std::max(highest_ratio, on->pixels[i].r / off->pixels[i].r);
  }
  EXPECT_LT(worst_off, 1e-6f);
  EXPECT_GT(lowest_ratio, 1 - 1e-5f) << "with colour bleeding an open point gets this fraction of the light";
  EXPECT_LT(highest_ratio, 1 + 1e-5f);
  EXPECT_GT(lit, 16u);  // the square covers about a sixth of the frame
}

TEST_F(MeshFileAmbientTest, LightShootingReplacesTheFixedAmbientOfAMeshFile) {
  // --ambient lightshot: the directional light meets the lone square once and escapes, and no
  // surface receives the light it reflects, so the measured IA is 0 in both modes: the fixed 0.5
  // of mesh files is replaced, not kept. Rave is the square's, as the light sees it.
  const Scene scene = load_scene(dark_square());
  EmbreeDevice device;
  const RayScene ray_scene(device, scene);
  ObscuranceSettings o = obscurance_of(scene);
  ASSERT_TRUE(o.open_ambient);
  o.ambient = "lightshot";
  o.lightshot_paths = 20000;
  for (bool cb : {true, false}) {
    o.color_bleeding = cb;
    std::optional<LightShotAmbient> shot;
    const AmbientTerm a = resolve_ambient(ray_scene, o, 0, &shot);
    ASSERT_TRUE(shot && shot->valid());
    EXPECT_EQ(a.source, AmbientSource::kLightShot);
    EXPECT_EQ(a.ambient_intensity, Rgb(0.0f)) << (cb ? "with" : "without") << " colour bleeding";
    EXPECT_NEAR(a.average_reflectivity.r, 0.1f, 1e-6f);
  }
}

// IA as `info --json` prints it, as `render --stats-json` and `bake`'s summary report it.
struct ReportedIa {
  float info, render, bake;
};

ReportedIa reported_ia(const std::string& scene, bool color_bleeding, const fs::path& dir) {
  const std::string mode = color_bleeding ? "on" : "off";
  const auto info = run_obscura("info " + scene + " --json --lightshot-paths 16");
  EXPECT_EQ(info.exit_code, 0) << info.output;
  const std::string stats = (dir / ("render_" + mode + ".json")).string(), png = (dir / "render.png").string();
  const auto render = run_obscura("render " + scene + " --width 8 --height 6 --spp 1 --obs-rays 1 --color-bleeding " +
                                  mode + " --stats-json " + stats + " -o " + png);
  EXPECT_EQ(render.exit_code, 0) << render.output;
  const std::string summary = (dir / ("bake_" + mode + ".json")).string();
  const auto bake = run_obscura("bake " + scene + " --rays 4 --color-bleeding " + mode + " -o " + summary);
  EXPECT_EQ(bake.exit_code, 0) << bake.output;
  ReportedIa ia{-1, -2, -3};
  try {
    const auto i = nlohmann::json::parse(info.output.substr(info.output.find('{')));
    ia.info = i.at("IA").at(color_bleeding ? "color_bleeding" : "no_color_bleeding").at(0).get<float>();
    std::ifstream r(stats), b(summary);
    ia.render = nlohmann::json::parse(r).at("IA").at(0).get<float>();
    ia.bake = nlohmann::json::parse(b).at("IA").at(0).get<float>();
  } catch (const std::exception& e) {
    ADD_FAILURE() << e.what() << "\n" << info.output;
  }
  return ia;
}

TEST_F(MeshFileAmbientTest, InfoPrintsTheIaThatRenderAndBakeUse) {
  const std::string mesh = dark_square();
  // A JSON scene whose settings override Rave: info used to ignore a scene's settings.
  const std::string json = write("box.json", R"({"version": 1,
    "materials": {"grey": {"color": [0.5, 0.5, 0.5]}, "lamp": {"color": [0, 0, 0], "emission": [4, 4, 4]}},
    "objects": [{"box": {"min": [0, 0, 0], "max": [1, 1, 1]}, "material": "grey"},
                {"quad": {"corner": [0.4, 0.99, 0.4], "edge_u": [0.2, 0, 0], "edge_v": [0, 0, 0.2]}, "material": "lamp"}],
    "obscurance": {"average_reflectivity": 0.3}})");
  for (const std::string& scene : {mesh, json})
    for (bool cb : {true, false}) {
      SCOPED_TRACE(scene + (cb ? " with" : " without") + " colour bleeding");
      const ReportedIa ia = reported_ia(scene, cb, dir_);
      EXPECT_FLOAT_EQ(ia.info, ia.render);
      EXPECT_FLOAT_EQ(ia.render, ia.bake);
    }
}

}  // namespace
}  // namespace obscura
