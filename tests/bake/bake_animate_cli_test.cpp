// `obscura bake --animate` end to end: every frame's files are `bake --frame N`'s byte for byte,
// later frames recompute only part of the scene, the .glb plays the frames (validator-clean,
// morph targets that rebuild each frame's colours, the ball's node moving), and input that does
// not fit fails before any work.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "support/command.h"
#include "support/gltf_checks.h"
#include "support/scratch_dir_test.h"

namespace fs = std::filesystem;

namespace {

using obscura::testing::run_command;
using obscura::testing::run_obscura;

std::string bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string numbered(const std::string& prefix, int frame, const std::string& ext) {
  char name[64];
  std::snprintf(name, sizeof name, "%s%04d%s", prefix.c_str(), frame, ext.c_str());
  return name;
}

std::vector<std::vector<double>> read_csv(const std::string& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

using obscura::testing::expect_valid_gltf;
using obscura::testing::Glb;

class BakeAnimateCli : public obscura::testing::ScratchDirTest {
 protected:
  BakeAnimateCli() : ScratchDirTest("bake_animate_cli") {}
};

TEST_F(BakeAnimateCli, EveryFrameIsThatFramesBakeByteForByte) {
  for (const std::string target : {"vertex", "patch"}) {
    const std::string settings = " --target " + target + " --rays 8 --patch-size 0.08 ";
    const auto r = run_obscura("bake builtin:cornell-moving --animate --frames 0:3" + settings + "-o " +
                               path(target + "_####.csv") + " -o " + path(target + "_####.ply") + " -o " +
                               path(target + ".json"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const nlohmann::json summary = nlohmann::json::parse(std::ifstream(path(target + ".json")));
    const size_t elements = summary["elements"].get<size_t>();
    ASSERT_EQ(summary["per_frame"].size(), 4u);
    EXPECT_EQ(summary["per_frame"][0]["recomputed"].get<size_t>(), elements) << "the first frame is a whole bake";
    for (int frame = 0; frame <= 3; ++frame) {
      const auto s = run_obscura("bake builtin:cornell-moving --frame " + std::to_string(frame) + settings + "-o " +
                                 path("one.csv") + " -o " + path("one.ply"));
      ASSERT_EQ(s.exit_code, 0) << s.output;
      EXPECT_EQ(bytes(path(numbered(target + "_", frame, ".csv"))), bytes(path("one.csv"))) << target << " frame " << frame;
      EXPECT_EQ(bytes(path(numbered(target + "_", frame, ".ply"))), bytes(path("one.ply"))) << target << " frame " << frame;
      if (frame > 0) {
        const size_t recomputed = summary["per_frame"][frame]["recomputed"].get<size_t>();
        EXPECT_GT(recomputed, 0u) << "the ball's own elements at least";
        EXPECT_LT(recomputed, elements) << "the ball cannot reach the whole box";
      }
    }
    EXPECT_NE(bytes(path(numbered(target + "_", 0, ".csv"))), bytes(path(numbered(target + "_", 3, ".csv"))));
  }
}

TEST_F(BakeAnimateCli, TheGlbPlaysTheFrames) {
  const auto r = run_obscura("bake builtin:cornell-moving --animate --frames 0:3 --rays 8 --color-bleeding off -o " +
                             path("a.glb") + " -o " + path("f_####.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_valid_gltf(path("a.glb"));
  const Glb glb(path("a.glb"));
  ASSERT_EQ(glb.json["animations"].size(), 1u);
  const nlohmann::json& animation = glb.json["animations"][0];
  bool ball_moves = false;
  size_t weight_channels = 0;
  for (const auto& c : animation["channels"]) {
    const std::string node = glb.json["nodes"][c["target"]["node"].get<int>()]["name"];
    if (c["target"]["path"] == "translation") ball_moves = ball_moves || node.find("ball") != std::string::npos;
    if (c["target"]["path"] == "weights") {
      ++weight_channels;
      EXPECT_EQ(animation["samplers"][c["sampler"].get<int>()]["interpolation"], "STEP");
    }
  }
  EXPECT_TRUE(ball_moves);
  EXPECT_GT(weight_channels, 0u);
  // Frame k's COLOR_0 is the base plus target k-1; without colour bleeding COLOR_0 is W itself
  // (clamped to 1), which the CSV of that frame holds.
  for (int frame = 1; frame <= 3; ++frame) {
    std::vector<float> colours;
    for (const auto& mesh : glb.json["meshes"]) {
      const nlohmann::json& primitive = mesh["primitives"][0];
      std::vector<float> c = glb.floats(primitive["attributes"]["COLOR_0"].get<int>());
      if (primitive.contains("targets")) {
        ASSERT_EQ(primitive["targets"].size(), 3u);
        const nlohmann::json& accessor = glb.json["accessors"][primitive["targets"][frame - 1]["COLOR_0"].get<int>()];
        if (accessor.contains("sparse")) {
          const auto indices = glb.view<uint32_t>(accessor["sparse"]["indices"]["bufferView"].get<int>());
          const auto deltas = glb.view<float>(accessor["sparse"]["values"]["bufferView"].get<int>());
          for (size_t i = 0; i < indices.size(); ++i)
            for (int k = 0; k < 3; ++k) c[3 * indices[i] + k] += deltas[3 * i + k];
        }
      }
      colours.insert(colours.end(), c.begin(), c.end());
    }
    const auto rows = read_csv(path(numbered("f_", frame, ".csv")));
    ASSERT_EQ(colours.size(), 3 * rows.size());
    for (size_t i = 0; i < rows.size(); ++i)
      for (int k = 0; k < 3; ++k)
        ASSERT_NEAR(colours[3 * i + k], std::min(1.0, rows[i][6 + k]), 1e-6) << "frame " << frame << " vertex " << i;
  }
}

TEST_F(BakeAnimateCli, ThePreviewVideoHasEveryFrame) {
  const auto r = run_obscura("bake builtin:cornell-moving --animate --frames 0:2 --rays 4 --preview " +
                             path("p.mp4"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto probe = run_command("ffprobe", "-v error -count_frames -select_streams v:0 -show_entries "
                                            "stream=nb_read_frames -of csv=p=0 " + path("p.mp4"));
  ASSERT_EQ(probe.exit_code, 0) << probe.output;
  EXPECT_EQ(std::stoi(probe.output), 3);
  EXPECT_TRUE(fs::exists(path("p_frames/frame_0002.png")));
}

TEST_F(BakeAnimateCli, InputThatDoesNotFitFailsBeforeAnyWork) {
  struct Case {
    std::string args, message;
    int exit_code;
  };
  const std::vector<Case> cases = {
      {"bake builtin:cornell-box --animate -o " + path("f_####.csv"), "no animation", 1},
      {"bake builtin:cornell-moving --animate --target atlas -o " + path("a.exr"), "per vertex or per patch", 1},
      {"bake builtin:cornell-moving --animate -o " + path("f.csv"), "frame number pattern", 1},
      {"bake builtin:cornell-moving --animate --checkpoint " + path("c.bin") + " -o " + path("f_####.csv"), "--checkpoint", 1},
      {"bake builtin:cornell-moving --animate --frames 2:1 -o " + path("f_####.csv"), "--frames", 1},
      {"bake builtin:cornell-moving --frames 0:1 -o " + path("f_####.csv"), "--animate", 2},
      {"bake builtin:cornell-moving --animate --frame 2 -o " + path("f_####.csv"), "--frame", 2},
      {"bake builtin:cornell-moving --animate --expand-direct -o " + path("f_####.csv"), "expand", 1},
  };
  for (const Case& c : cases) {
    const auto r = run_obscura(c.args);
    EXPECT_EQ(r.exit_code, c.exit_code) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
  }
  for (const auto& entry : fs::directory_iterator(dir_)) ADD_FAILURE() << "written: " << entry.path();
}

}  // namespace
