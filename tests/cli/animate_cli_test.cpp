// `obscura animate` end to end: its frames are `render --frame N`'s byte for byte, a restart
// renders only what is missing or was rendered from something else, an interrupted job keeps its
// finished frames and no partial one, the .mp4 holds the frames, and bad input fails before any
// work.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "image/image_io.h"
#include "support/command.h"
#include "support/scratch_dir_test.h"

namespace fs = std::filesystem;

namespace {

using Result = obscura::testing::CommandResult;
Result run(const std::string& args) { return obscura::testing::run_obscura(args); }

std::string bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Small frames: the ball rolls across the box in a few hundred pixels.
const std::string kSmall = " --width 40 --height 30 --spp 2 --obs-rays 2 ";

class AnimateCli : public obscura::testing::ScratchDirTest {
 protected:
  AnimateCli() : ScratchDirTest("animate_cli") {}
  nlohmann::json stats(const std::string& name) { return nlohmann::json::parse(std::ifstream(path(name))); }
};

TEST_F(AnimateCli, FramesAreTheRendersOfThoseFrames) {
  const Result r = run("animate builtin:cornell-moving --frames 0:2" + kSmall + "-o " + path("f_####.png") + " -o " +
                       path("f_####.exr") + " --stats-json " + path("a.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (int frame = 0; frame <= 2; ++frame) {
    const std::string name = "r" + std::to_string(frame) + ".png";
    const Result s = run("render builtin:cornell-moving --frame " + std::to_string(frame) + kSmall + "-o " + path(name));
    ASSERT_EQ(s.exit_code, 0) << s.output;
    char numbered[16];
    std::snprintf(numbered, sizeof numbered, "f_%04d.png", frame);
    EXPECT_EQ(bytes(path(numbered)), bytes(path(name))) << "frame " << frame;
    std::snprintf(numbered, sizeof numbered, "f_%04d.exr", frame);
    EXPECT_TRUE(fs::exists(path(numbered)));
  }
  // The ball moves: consecutive frames differ.
  EXPECT_NE(bytes(path("f_0000.png")), bytes(path("f_0002.png")));
  const nlohmann::json a = stats("a.json");
  EXPECT_EQ(a["rendered"], 3);
  EXPECT_EQ(a["skipped"], 0);
  EXPECT_EQ(a["per_frame"].size(), 3u);
  EXPECT_FALSE(fs::exists(path("f_0003.png")));
}

TEST_F(AnimateCli, ARestartRendersOnlyWhatIsMissingOrStale) {
  const std::string command = "animate builtin:cornell-moving --frames 0:3" + kSmall + "-o " + path("f_####.png") +
                              " --stats-json " + path("a.json");
  ASSERT_EQ(run(command).exit_code, 0);
  const std::string frame2 = bytes(path("f_0002.png"));
  fs::remove(path("f_0002.png"));
  Result r = run(command);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(stats("a.json")["rendered"], 1);
  EXPECT_EQ(stats("a.json")["skipped"], 3);
  EXPECT_EQ(bytes(path("f_0002.png")), frame2) << "the re-rendered frame is the same";
  // Everything done: nothing to render.
  ASSERT_EQ(run(command).exit_code, 0);
  EXPECT_EQ(stats("a.json")["rendered"], 0);
  // Other settings: every frame is stale.
  r = run(command + " --seed 9");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(stats("a.json")["rendered"], 4);
  EXPECT_NE(bytes(path("f_0002.png")), frame2);
  // Extending the range renders only the new frames.
  r = run("animate builtin:cornell-moving --frames 2:5" + kSmall + "--seed 9 -o " + path("f_####.png") +
          " --stats-json " + path("a.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(stats("a.json")["rendered"], 2);
  EXPECT_EQ(stats("a.json")["skipped"], 2);
}

TEST_F(AnimateCli, AnInterruptedJobKeepsItsFinishedFramesAndResumes) {
  // Frames of about a second each. SIGINT once frame 0 is written lands inside a later frame,
  // however slowly a loaded machine starts the job (a fixed delay could arrive before the
  // handler is installed, and the default action would kill it).
  const std::string command = "animate builtin:cornell-moving --frames 0:5 --width 240 --height 180 --spp 16 --threads 1 -o " +
                              path("f_####.png") + " --stats-json " + path("a.json");
  const Result r = obscura::testing::run_command(
      "sh", "-c '" + obscura::testing::obscura_binary() + " " + command + " & job=$!; i=0; while [ ! -e " +
                path("f_0000.png") + " ] && [ $i -lt 1200 ]; do sleep 0.05; i=$((i+1)); done; kill -INT $job; wait $job'");
  if (r.exit_code == 0) GTEST_SKIP() << "the job finished before the interrupt";
  ASSERT_EQ(r.exit_code, 130) << r.output;
  EXPECT_NE(r.output.find("the same command resumes"), std::string::npos) << r.output;
  int kept = 0;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name.rfind("f_", 0) == 0 || name == "f_frames.json") << "a partial or temporary file: " << name;
    if (name.rfind("f_0", 0) == 0) {
      ++kept;
      EXPECT_NO_THROW(obscura::read_image(entry.path().string())) << name;
    }
  }
  EXPECT_LT(kept, 6);
  const Result resumed = run(command);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_EQ(stats("a.json")["rendered"], 6 - kept);
  EXPECT_EQ(stats("a.json")["skipped"], kept);
}

TEST_F(AnimateCli, TheVideoHoldsTheFrames) {
  const Result r = run("animate builtin:cornell-moving --frames 0:4" + kSmall + "-o " + path("v.mp4"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(fs::exists(path("v.mp4")));
  EXPECT_TRUE(fs::exists(path("v_frames/frame_0004.png"))) << "the frames are kept beside the video";
  // ffprobe (Debian's ffmpeg package) counts the decoded frames and reads the rate.
  const Result probe = obscura::testing::run_command(
      "ffprobe", "-v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames,r_frame_rate,width,height "
                 "-of json " + path("v.mp4"));
  ASSERT_EQ(probe.exit_code, 0) << probe.output;
  const nlohmann::json p = nlohmann::json::parse(probe.output)["streams"][0];
  EXPECT_EQ(p["nb_read_frames"], "5");
  EXPECT_EQ(p["width"], 40);
  EXPECT_EQ(p["height"], 30);
  // Frame 3 of the video is frame 3's PNG up to H.264's loss.
  const Result extract = obscura::testing::run_command(
      "ffmpeg", "-v error -nostdin -y -i " + path("v.mp4") + " -vf 'select=eq(n\\,3)' -frames:v 1 " + path("x.png"));
  ASSERT_EQ(extract.exit_code, 0) << extract.output;
  const obscura::Image decoded = obscura::read_image(path("x.png")), frame = obscura::read_image(path("v_frames/frame_0003.png"));
  ASSERT_EQ(decoded.width, frame.width);
  ASSERT_EQ(decoded.height, frame.height);
  double difference = 0;
  const auto& a = decoded.layers[0].pixels;
  const auto& b = frame.layers[0].pixels;
  for (size_t i = 0; i < a.size(); ++i) difference += std::abs(a[i].r - b[i].r) + std::abs(a[i].g - b[i].g) + std::abs(a[i].b - b[i].b);
  EXPECT_LT(difference / (3.0 * a.size()), 0.03) << "mean absolute difference per channel";
}

TEST_F(AnimateCli, BadInputFailsBeforeAnyWork) {
  struct Case {
    std::string args, message;
    int exit_code;
  };
  const std::vector<Case> cases = {
      {"animate builtin:cornell-box -o " + path("f_####.png"), "has no animation", 1},
      {"animate builtin:cornell-moving --frames 3:1 -o " + path("f_####.png"), "--frames", 1},
      {"animate builtin:cornell-moving --frames 0:100000 -o " + path("f_####.png"), "outside the animation", 1},
      {"animate builtin:cornell-moving --frames x -o " + path("f_####.png"), "not a frame range", 1},
      {"animate builtin:cornell-moving -o " + path("frame.png"), "frame number pattern", 1},
      {"animate builtin:cornell-moving -o " + path("f_####.gif"), "unknown image format", 1},
      {"animate builtin:cornell-moving -o " + path("missing/f_####.png"), "cannot write", 3},
      {"animate builtin:cornell-moving --spp 0 -o " + path("f_####.png"), "--spp", 1},
  };
  for (const Case& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.exit_code, c.exit_code) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
  }
  // Without ffmpeg a video is refused before the first frame.
  const Result r = obscura::testing::run_command("PATH=" + path("") + " " + obscura::testing::obscura_binary(),
                                                 "animate builtin:cornell-moving --frames 0:1" + kSmall + "-o " + path("v.mp4"));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("ffmpeg is not on PATH"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("v_frames/frame_0000.png")));
  for (const auto& entry : fs::directory_iterator(dir_))
    EXPECT_TRUE(entry.is_directory()) << "no output: " << entry.path();
}

// --reuse obscurance on a light animation (the default there): the frames are still `render
// --frame N`'s byte for byte, later frames trace shadow rays only, and the stats say so.
TEST_F(AnimateCli, LightAnimationReuseKeepsTheFramesOfRender) {
  const Result r = run("animate builtin:kitchen-vase-lamp --frames 10:12" + kSmall + "-o " + path("l_####.png") +
                       " --stats-json " + path("l.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("--reuse obscurance"), std::string::npos) << r.output;
  for (int frame : {10, 12}) {
    const Result s = run("render builtin:kitchen-vase-lamp --frame " + std::to_string(frame) + kSmall + "-o " +
                         path("r.png"));
    ASSERT_EQ(s.exit_code, 0) << s.output;
    EXPECT_EQ(bytes(path("l_00" + std::to_string(frame) + ".png")), bytes(path("r.png"))) << "frame " << frame;
  }
  const nlohmann::json l = stats("l.json");
  EXPECT_EQ(l["reuse"], "obscurance");
  const nlohmann::json& later = l["per_frame"][1];
  EXPECT_EQ(later["rays"]["camera"], 0);
  EXPECT_EQ(later["rays"]["obscurance"], 0);
  EXPECT_GT(later["rays"]["shadow"], 0);
  EXPECT_EQ(later["native_spp_mean"], 0.0);
  EXPECT_EQ(later["reused_spp_mean"], 2.0);
  EXPECT_GT(later["peak_cache_bytes"], 0);
}

// Where objects move the default falls back to independent frames and says why; asking for the
// reuse there is an error naming the moving object, before any frame.
TEST_F(AnimateCli, ReuseThatDoesNotApplyFallsBackOrFails) {
  const Result fallback = run("animate builtin:cornell-moving --frames 0:0" + kSmall + "-o " + path("m_####.png") +
                              " --stats-json " + path("m.json"));
  ASSERT_EQ(fallback.exit_code, 0) << fallback.output;
  EXPECT_NE(fallback.output.find("'ball' moves"), std::string::npos) << fallback.output;
  EXPECT_EQ(stats("m.json")["reuse"], "none");

  const Result refused = run("animate builtin:cornell-moving --reuse obscurance --frames 0:0" + kSmall + "-o " +
                             path("x_####.png"));
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_NE(refused.output.find("--reuse"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("'ball' moves"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(path("x_0000.png")));

  const Result unknown = run("animate builtin:kitchen-vase-lamp --reuse sometimes" + kSmall + "-o " + path("y_####.png"));
  EXPECT_NE(unknown.exit_code, 0);
  EXPECT_NE(unknown.output.find("--reuse"), std::string::npos) << unknown.output;

  const Result pathtrace = run("animate builtin:kitchen-vase-lamp --integrator pathtrace --reuse obscurance --frames 0:0" +
                               kSmall + "-o " + path("z_####.png"));
  EXPECT_NE(pathtrace.exit_code, 0);
  EXPECT_NE(pathtrace.output.find("pathtrace"), std::string::npos) << pathtrace.output;
}

}  // namespace
