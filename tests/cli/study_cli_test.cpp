// obscura study samplers and render --adaptive end to end: outputs, the cached reference on a
// rerun, and clear errors with the documented exit codes (2 usage, 1 bad input).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/command.h"
#include "support/scratch_dir_test.h"

namespace fs = std::filesystem;

namespace {

using Result = obscura::testing::CommandResult;
Result run(const std::string& args) { return obscura::testing::run_obscura(args); }

class StudyCli : public obscura::testing::ScratchDirTest {
 protected:
  StudyCli() : ScratchDirTest("study_cli") {}
};

TEST_F(StudyCli, WritesCsvMapsAndTableAndReusesTheReference) {
  const std::string args = "study samplers builtin:cornell-box --samples 4,9 --runs 2 --resolution 32x24 "
                           "--reference-rays 128 --samplers random,halton,sobol --out " + dir_.string();
  const Result r = run(args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("efficiency 1/(MSE x time) relative to random"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("cached"), std::string::npos) << r.output;
  for (const char* f : {"samplers.csv", "maps/variance.png", "maps/mse_sobol_9.png", "maps/scales.csv",
                        "mse_vs_time.gp", "mse_vs_time.dat"})
    EXPECT_TRUE(fs::exists(dir_ / f)) << f;
  std::ifstream csv(dir_ / "samplers.csv");
  std::string line;
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 1 + 3 * 2);
  const Result again = run(args);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("cached"), std::string::npos) << again.output;
}

TEST_F(StudyCli, BadArgumentsAreClearErrors) {
  const std::string base = "study samplers builtin:cornell-box --out " + dir_.string() + " ";
  EXPECT_EQ(run(base + "--samplers sobol,nope").exit_code, 2);
  EXPECT_EQ(run(base + "--samples 4,x").exit_code, 2);
  EXPECT_EQ(run("study").exit_code, 2);
  Result r = run(base + "--resolution 160");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("--resolution"), std::string::npos) << r.output;
  r = run(base + "--runs 1");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("runs"), std::string::npos) << r.output;
  EXPECT_EQ(run(base + "--samples 4,0").exit_code, 1);
  EXPECT_EQ(run("study samplers " + (dir_ / "missing.json").string()).exit_code, 1);
}

TEST_F(StudyCli, AdaptiveRenderReportsTheRaysUsed) {
  const std::string out = (dir_ / "a.exr").string(), stats = (dir_ / "a.json").string();
  const Result r = run("render builtin:cornell-box --width 40 --height 30 --spp 1 --obs-rays 4 --adaptive "
                       "--target-error 0.05 --max-rays 64 -o " + out + " --stats-json " + stats);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("adaptive:"), std::string::npos) << r.output;
  std::ifstream f(stats);
  const nlohmann::json j = nlohmann::json::parse(f);
  const nlohmann::json& a = j.at("adaptive");
  EXPECT_EQ(a.at("batch_rays"), 4);
  EXPECT_GE(a.at("mean_rays").get<double>(), 8.0);  // at least two batches
  EXPECT_LE(a.at("max_rays").get<int>(), 64);
  uint64_t total = 0;
  for (const auto& bin : a.at("histogram")) total += bin.at(1).get<uint64_t>();
  EXPECT_EQ(total, a.at("estimates").get<uint64_t>());
  EXPECT_EQ(j.at("settings").at("obscurance").at("target_error"), 0.05f);

  EXPECT_EQ(run("render builtin:cornell-box --adaptive -o " + out).exit_code, 2);
  EXPECT_EQ(run("render builtin:cornell-box --target-error 0.1 -o " + out).exit_code, 2);
  EXPECT_EQ(run("render builtin:cornell-box --adaptive --target-error -1 -o " + out).exit_code, 1);
  EXPECT_EQ(run("render builtin:cornell-box --obs-rays 8 --adaptive --target-error 0.1 --max-rays 4 -o " + out).exit_code, 1);
  EXPECT_EQ(run("render builtin:cornell-box --integrator ao --adaptive --target-error 0.1 -o " + out).exit_code, 1);
}

}  // namespace
