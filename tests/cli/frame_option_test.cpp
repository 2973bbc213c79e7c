// `--frame N` on render, bake, probe and info: the scene at that frame, the same dmax at every
// frame of an animation, and errors naming the frame range.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "support/command.h"
#include "support/scratch_dir_test.h"

namespace obscura {
namespace {

using testing::run_obscura;

class FrameOption : public testing::ScratchDirTest {
 protected:
  FrameOption() : ScratchDirTest("frame") {}

  // A 4 x 4 floor and a ball that rolls from its centre to x = 4, past the floor's edge (x = 2):
  // the bounds over the animation reach x = 4.3, the rest pose's only x = 2.
  std::string scene(bool animated) const {
    return write(animated ? "moving.json" : "static.json", R"({"version": 1,
      "objects": [{"name": "floor", "quad": {"corner": [-2,0,-2], "edge_u": [0,0,4], "edge_v": [4,0,0]}},
                  {"name": "ball", "sphere": {"center": [0,0.3,0], "radius": 0.3, "segments": 16}}],
      "lights": [{"type": "point", "name": "bulb", "position": [0,3,0], "intensity": [3,3,3]}])" +
                   std::string(animated ? R"(, "animation": {"fps": 24, "frames": [0, 48], "tracks": [
        {"object": "ball", "translate": {"times": [0, 48], "values": [[0,0,0], [4,0,0]]}}]})"
                                        : "") +
                   "}");
  }

  double render_dmax(const std::string& scene_file, const std::string& frame) const {
    const std::string stats = path("stats" + frame + ".json");
    const auto r = run_obscura("render " + scene_file + (frame.empty() ? "" : " --frame " + frame) +
                               " --width 8 --height 6 --spp 1 -o " + path("r.png") + " --stats-json " + stats);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    std::ifstream in(stats);
    return nlohmann::json::parse(in).at("dmax").get<double>();
  }

  double probe_w(const std::string& scene_file, const std::string& frame) const {
    const auto r = run_obscura("probe " + scene_file + " --frame " + frame + " --point 0.35,0,0 --normal 0,1,0 2>/dev/null");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(r.output).at("W").at(0).get<double>();
  }
};

TEST_F(FrameOption, DmaxIsTheSameAtEveryFrameAndCoversTheMotion) {
  const std::string moving = scene(true);
  const double first = render_dmax(moving, "0"), last = render_dmax(moving, "48"), rest = render_dmax(moving, "");
  EXPECT_EQ(first, last);
  EXPECT_EQ(first, rest);
  EXPECT_NEAR(first, 0.4 * 6.3, 1e-5);  // x from -2 to 4.3
  EXPECT_NEAR(render_dmax(scene(false), ""), 0.4 * 4, 1e-5);  // the static scene: its own 4 m
}

TEST_F(FrameOption, ProbeSeesTheBallLeave) {
  // Beside the ball at frame 0 (0.35 m from its contact point), open sky once it has gone: with
  // colour bleeding an open point's W is Rave (0.8) exactly, as every ray escapes.
  const std::string moving = scene(true);
  const double beside = probe_w(moving, "0"), open = probe_w(moving, "48");
  EXPECT_NEAR(open, 0.8, 1e-6);
  EXPECT_LT(beside, 0.75);
}

TEST_F(FrameOption, OutOfRangeOrStaticSceneIsAnErrorInEveryCommand) {
  const std::string moving = scene(true), still = scene(false);
  for (const std::string command : {"render", "bake", "probe", "info"}) {
    const std::string tail = command == "probe"  ? " --point 0,0,0 --normal 0,1,0"
                             : command == "info" ? ""
                                                 : " -o " + path(command == "bake" ? "x.csv" : "x.png");
    const auto out = run_obscura(command + " " + moving + " --frame 49" + tail);
    EXPECT_NE(out.exit_code, 0) << command;
    EXPECT_NE(out.output.find("moving.json: frame 49 is outside the animation's frames 0 to 48"), std::string::npos)
        << command << ": " << out.output;
    const auto none = run_obscura(command + " " + still + " --frame 0" + tail);
    EXPECT_NE(none.exit_code, 0) << command;
    EXPECT_NE(none.output.find("static.json: --frame needs an animated scene"), std::string::npos)
        << command << ": " << none.output;
  }
  EXPECT_FALSE(std::filesystem::exists(path("x.png")));
  EXPECT_FALSE(std::filesystem::exists(path("x.csv")));
}

TEST_F(FrameOption, InfoPrintsTheAnimation) {
  const auto text = run_obscura("info builtin:cornell-moving");
  ASSERT_EQ(text.exit_code, 0) << text.output;
  EXPECT_NE(text.output.find("animation    frames 0 .. 72 at 24 fps (3 s)"), std::string::npos) << text.output;
  EXPECT_NE(text.output.find("moving     ball"), std::string::npos) << text.output;
  const auto json = run_obscura("info " + scene(true) + " --json 2>/dev/null");
  ASSERT_EQ(json.exit_code, 0) << json.output;
  const auto a = nlohmann::json::parse(json.output).at("animation");
  EXPECT_EQ(a.at("frames"), nlohmann::json({0, 48}));
  EXPECT_EQ(a.at("moving_objects"), nlohmann::json({"ball"}));
  EXPECT_EQ(nlohmann::json::parse(run_obscura("info " + scene(false) + " --json 2>/dev/null").output).at("animation"),
            nullptr);
}

}  // namespace
}  // namespace obscura
