// The command end to end: built-in scenes render, every output appears, and bad input gives a
// clear message, a non-zero exit and no output file.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "image/image_io.h"
#include "support/command.h"
#include "support/scratch_dir_test.h"

namespace fs = std::filesystem;

namespace {

using Result = obscura::testing::CommandResult;
Result run(const std::string& args) { return obscura::testing::run_obscura(args); }

class Cli : public obscura::testing::ScratchDirTest {
 protected:
  Cli() : ScratchDirTest("cli") {}
  bool no_files_but(std::initializer_list<std::string> allowed) const {
    for (const auto& e : fs::directory_iterator(dir_)) {
      bool ok = false;
      for (const auto& a : allowed) ok = ok || e.path().filename() == a;
      if (!ok) return false;
    }
    return true;
  }
};

TEST_F(Cli, RendersCornellBoxToPngExrAndStats) {
  const Result r = run("render builtin:cornell-box --width 80 --height 60 --spp 2 -o " + path("c.png") + " -o " +
                    path("c.exr") + " --stats-json " + path("s.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("Mrays/s"), std::string::npos) << r.output;
  const obscura::Image exr = obscura::read_image(path("c.exr"));
  EXPECT_EQ(exr.width, 80);
  for (const char* aov : {"final", "obscurance", "diffuse", "direct", "indirect", "specular"})
    EXPECT_NE(exr.find(aov), nullptr) << aov;
  const obscura::Image png = obscura::read_image(path("c.png"));
  EXPECT_EQ(png.height, 60);
  const auto stats = nlohmann::json::parse(std::ifstream(path("s.json")));
  EXPECT_GT(stats["seconds"].get<double>(), 0);
  EXPECT_GT(stats["rays"]["obscurance"].get<uint64_t>(), 0u);
  EXPECT_GT(stats["mrays_per_s"].get<double>(), 0);
  EXPECT_EQ(stats["rays"]["camera"].get<uint64_t>(), 80u * 60u * 2u);
}

TEST_F(Cli, EveryIntegratorRuns) {
  for (const char* integrator : {"obscurance", "pathtrace", "ao"}) {
    const Result r = run(std::string("render builtin:cornell-box --width 32 --height 24 --spp 1 --integrator ") +
                      integrator + " -o " + path(std::string(integrator) + ".exr"));
    EXPECT_EQ(r.exit_code, 0) << r.output;
  }
}

// `--integrator ao` casts 1 AO ray per sample unless --obs-rays (or the scene's own
// obscurance.rays) says more: also for mesh files, which carry an obscurance block of their own
// (the fixed ambient intensity), and for scenes whose obscurance block leaves `rays` out.
TEST_F(Cli, AoCastsOneRayPerSampleUnlessAsked) {
  // A floor and a slanted card over it, so that AO rays both escape and hit.
  write("floor.obj", "v -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nv -1 0.3 0\nv 1 0.3 0\nv 0 0.6 1\n"
                     "f 1 3 2\nf 1 4 3\nf 5 6 7\n");
  write("dmax.json", R"({"version": 1, "objects": [{"mesh": "floor.obj"}], "obscurance": {"dmax": 0.5}})");
  write("rays.json", R"({"version": 1, "objects": [{"mesh": "floor.obj"}], "obscurance": {"rays": 4}})");
  auto obscurance_rays = [&](const std::string& scene, const std::string& extra) {
    const Result r = run("render " + path(scene) + " --integrator ao --width 24 --height 16 --spp 2 " + extra +
                         " -o " + path("ao.png") + " --stats-json " + path("s.json"));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(std::ifstream(path("s.json")))["rays"]["obscurance"].get<uint64_t>();
  };
  for (const char* scene : {"floor.obj", "dmax.json"}) {
    const uint64_t one = obscurance_rays(scene, "--obs-rays 1");
    ASSERT_GT(one, 0u) << scene;
    EXPECT_EQ(obscurance_rays(scene, ""), one) << scene << ": the default is 1 AO ray per sample";
    EXPECT_EQ(obscurance_rays(scene, "--obs-rays 3"), 3 * one) << scene;
  }
  EXPECT_EQ(obscurance_rays("rays.json", ""), 4 * obscurance_rays("rays.json", "--obs-rays 1"));
}

TEST_F(Cli, ProbePrintsTheEstimateAsJson) {
  // The middle of the Cornell box floor, looking up.
  const Result r = run("probe builtin:cornell-box --point 0.278,0,0.28 --normal 0,1,0 --rays 256 --rho step "
                    "--color-bleeding off");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output.substr(r.output.find('{')));
  EXPECT_EQ(j["rays"], 256);
  for (int c = 0; c < 3; ++c) {
    EXPECT_GE(j["W"][c].get<double>(), 0.0);
    EXPECT_LE(j["W"][c].get<double>(), 1.0);
    EXPECT_GT(j["stderr"][c].get<double>(), 0.0);
  }
  EXPECT_EQ(j["Rave"].size(), 3u);
  EXPECT_EQ(j["IA"].size(), 3u);
}

TEST_F(Cli, DiffOfAnImageWithItselfIsZero) {
  ASSERT_EQ(run("render builtin:cornell-box --width 16 --height 12 --spp 1 -o " + path("a.exr")).exit_code, 0);
  const Result r = run("diff " + path("a.exr") + " " + path("a.exr") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j.size(), 6u);
  for (const auto& layer : j) EXPECT_EQ(layer["mse"].get<double>(), 0.0);
}

TEST_F(Cli, InfoReportsTheAmbientTerm) {
  const Result r = run("info builtin:cornell-box --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_GT(j["triangles"].get<int>(), 30);
  EXPECT_EQ(j["lights"]["area_triangles"], 2);
  EXPECT_GT(j["Rave"][0].get<double>(), 0.5);
}

// probe reports the IA a render uses at its point: with the default local term the floor by the
// back wall and the ceiling near the opening get different values, both differing from the
// scene's one light-shot IA.
TEST_F(Cli, ProbeReportsTheLocalIaAtItsPoint) {
  const Result floor = run("probe builtin:cornell-box --point 0.1,0,0.45 --normal 0,1,0 --rays 16");
  const Result ceiling = run("probe builtin:cornell-box --point 0.28,0.548,0.03 --normal 0,-1,0 --rays 16");
  ASSERT_EQ(floor.exit_code, 0) << floor.output;
  ASSERT_EQ(ceiling.exit_code, 0) << ceiling.output;
  const auto a = nlohmann::json::parse(floor.output), b = nlohmann::json::parse(ceiling.output);
  EXPECT_EQ(a["IA_source"], "local");
  EXPECT_EQ(a["IA_scene"], b["IA_scene"]);
  EXPECT_GT(a["IA"][1].get<double>(), 1.5 * b["IA"][1].get<double>());
  EXPECT_NE(a["IA"], a["IA_scene"]);
}

// The issue-4 options: the policy and light shooting reach the stats JSON, info reports the
// light-shot term beside the analytic one, and bad values are usage errors.
TEST_F(Cli, NonDiffuseAndLightShotOptions) {
  const Result r = run("render builtin:kitchen-vase-mixed --width 24 --height 16 --spp 1 --nondiffuse ambient "
                       "--ambient lightshot --lightshot-paths 2000 --expand-direct --vpls 8 -o " + path("k.exr") +
                       " --stats-json " + path("s.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto stats = nlohmann::json::parse(std::ifstream(path("s.json")));
  EXPECT_EQ(stats["settings"]["obscurance"]["nondiffuse"], "ambient");
  EXPECT_EQ(stats["ambient"], "lightshot");
  EXPECT_EQ(stats["lightshot"]["paths"], 2000);
  // With --expand-direct the VPLs add the first bounce: the measured IA counts the later arrivals.
  EXPECT_EQ(stats["IA"], stats["ambient_field"]["IA"]);
  EXPECT_EQ(stats["ambient_field"]["min_bounce"], 3);
  EXPECT_EQ(stats["IA_source"], "light shot");
  EXPECT_NE(stats["IA"], stats["analytic"]["IA"]);
  const Result info = run("info builtin:cornell-aimed --json --lightshot-paths 5000");
  ASSERT_EQ(info.exit_code, 0) << info.output;
  const auto j = nlohmann::json::parse(info.output);
  EXPECT_GT(j["lightshot"]["Rave"][0].get<double>(), 2 * j["lightshot"]["Rave"][1].get<double>()) << "red wall";
  for (const char* mode : {"color_bleeding", "no_color_bleeding"}) {
    const auto& f = j["lightshot"][mode];
    EXPECT_GT(f["area_reached"].get<double>(), 0);
    EXPECT_LT(f["area_reached"].get<double>(), f["total_area"].get<double>());  // not the box's outside
    EXPECT_GT(f["IA_standard_error"][0].get<double>(), 0);
    EXPECT_LT(f["local_IA"]["p05"].get<double>(), f["local_IA"]["p95"].get<double>());
  }
  EXPECT_EQ(run("render builtin:cornell-box --nondiffuse mirror").exit_code, 2);
  EXPECT_EQ(run("render builtin:cornell-box --ambient radiosity").exit_code, 2);
  EXPECT_EQ(run("render builtin:cornell-box --translucent-occluder 2").exit_code, 1);  // out of range
  write("bad.json", R"({"version": 1, "obscurance": {"nondiffuse": "mirror"},
                        "objects": [{"quad": {"corner": [0,0,0], "edge_u": [1,0,0], "edge_v": [0,0,1]}}]})");
  const Result bad = run("render " + path("bad.json") + " -o " + path("x.png"));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.output.find("nondiffuse"), std::string::npos) << bad.output;
}

TEST_F(Cli, MissingSceneFileIsAClearError) {
  const Result r = run("render " + path("nope.json") + " -o " + path("x.png"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("nope.json"), std::string::npos) << r.output;
  EXPECT_TRUE(no_files_but({}));
}

TEST_F(Cli, MisspeltKeyNamesTheKey) {
  write("s.json", R"({"version": 1, "materials": {"w": {"colour": [1, 1, 1]}},
                      "objects": [{"quad": {"corner": [0,0,0], "edge_u": [1,0,0], "edge_v": [0,0,1]}, "material": "w"}]})");
  const Result r = run("render " + path("s.json") + " -o " + path("x.png"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("/materials/w/colour"), std::string::npos) << r.output;
  EXPECT_TRUE(no_files_but({"s.json"}));
}

TEST_F(Cli, MisspeltRenderSettingNamesTheKey) {
  write("s.json", R"({"version": 1, "render": {"sppp": 4},
                      "objects": [{"quad": {"corner": [0,0,0], "edge_u": [1,0,0], "edge_v": [0,0,1]}}]})");
  const Result r = run("render " + path("s.json") + " -o " + path("x.png"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("/render/sppp"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("did you mean 'spp'"), std::string::npos) << r.output;
}

TEST_F(Cli, MalformedJsonNamesTheLine) {
  write("s.json", "{\n  \"version\": 1,\n  \"objects\": [,]\n}\n");
  const Result r = run("info " + path("s.json"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("line 3"), std::string::npos) << r.output;
}

TEST_F(Cli, UnwritableOutputLeavesNothing) {
  const Result r = run("render builtin:cornell-box --width 8 --height 8 --spp 1 -o " + path("missing/dir/x.png"));
  EXPECT_EQ(r.exit_code, 3);  // a system error: the reason is the system's
  EXPECT_NE(r.output.find("missing/dir/x.png"), std::string::npos) << r.output;
  EXPECT_TRUE(no_files_but({}));
}

TEST_F(Cli, UnknownOutputFormatIsRejectedBeforeRendering) {
  const Result r = run("render builtin:cornell-box -o " + path("x.jpg"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("x.jpg"), std::string::npos) << r.output;
}

TEST_F(Cli, BadOptionValuesAreRejected) {
  EXPECT_EQ(run("render builtin:cornell-box --rho cubic").exit_code, 2);
  EXPECT_EQ(run("render").exit_code, 2);
  EXPECT_EQ(run("render builtin:cornell-box --no-such-option").exit_code, 2);
  EXPECT_EQ(run("--help").exit_code, 0);
  EXPECT_NE(run("render builtin:cornell-box --spp 0 -o " + path("x.png")).exit_code, 0);
  EXPECT_NE(run("render builtin:nothing-like-this").exit_code, 0);
  EXPECT_NE(run("probe builtin:cornell-box --point 1,2 --normal 0,1,0").exit_code, 0);
  EXPECT_TRUE(no_files_but({}));
}

TEST_F(Cli, BadObjIndicesAndNanVerticesNeverCrash) {
  write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 0 1\nv nan 0 0\nf 1 2 3\nf 1 2 4\nf 1 1 2\n");
  const Result r = run("render " + path("bad.obj") + " --width 8 --height 8 --spp 1 -o " + path("x.png"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("warning"), std::string::npos) << r.output;
  write("worse.obj", "v 0 0 0\nv 1 0 0\nf 1 2 9\n");
  const Result w = run("render " + path("worse.obj") + " -o " + path("y.png"));
  EXPECT_EQ(w.exit_code, 1) << w.output;
  EXPECT_NE(w.output.find("worse.obj"), std::string::npos) << w.output;
  EXPECT_FALSE(fs::exists(path("y.png")));
}

TEST_F(Cli, CtrlCStopsCleanlyAndWritesNothing) {
  // A render far too long to finish, interrupted after a second with SIGINT.
  const std::string command = "timeout -s INT --preserve-status 1 " + std::string(OBSCURA_BINARY) +
                              " render builtin:cornell-box --spp 100000 -o " + path("x.png") + " -o " +
                              path("x.exr") + " --stats-json " + path("s.json") + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (size_t n = fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int status = pclose(pipe);
  ASSERT_TRUE(WIFEXITED(status)) << out;
  EXPECT_EQ(WEXITSTATUS(status), 130) << out;
  EXPECT_NE(out.find("interrupted"), std::string::npos) << out;
  EXPECT_TRUE(no_files_but({})) << "an interrupted render must leave no output, not even a temporary";
}

TEST_F(Cli, EmptySceneIsAnError) {
  write("empty.json", R"({"version": 1})");
  const Result r = run("render " + path("empty.json") + " -o " + path("x.png"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("empty.json"), std::string::npos) << r.output;
}

TEST_F(Cli, ZeroAreaLightIsAnError) {
  write("s.json", R"({"version": 1, "objects": [{"box": {"min": [0,0,0], "max": [1,1,1]}}],
                      "lights": [{"type": "area", "quad": {"corner": [0,2,0], "edge_u": [0,0,0], "edge_v": [1,0,0]},
                                  "emission": [1,1,1]}]})");
  const Result r = run("render " + path("s.json") + " -o " + path("x.png"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("/lights/0"), std::string::npos) << r.output;
}

}  // namespace
