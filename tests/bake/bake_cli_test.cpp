// `obscura bake` end to end: every output format appears and reads back, the .glb files pass the
// Khronos glTF validator, and bad requests fail before any work with a clear message and no file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "image/image_io.h"
#include "support/command.h"

namespace fs = std::filesystem;
using obscura::testing::run_command;
using obscura::testing::run_obscura;

namespace {

class BakeCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("obscura_bake_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  size_t file_count() const {
    size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++n;
    return n;
  }
  fs::path dir_;
};

// tools/gltf-validator, found from the tests' data directory (tests/data).
std::string validator_script() {
  return (fs::path(OBSCURA_TEST_DATA).parent_path().parent_path() / "tools" / "gltf-validator" /
          "validate.js")
      .string();
}

void expect_valid_gltf(const std::string& file) {
  const std::string script = validator_script();
  ASSERT_TRUE(fs::exists(fs::path(script).parent_path() / "node_modules" / "gltf-validator"))
      << "the glTF validator is missing: run scripts/setup";
  const auto r = run_command("node", script + " " + file);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json report = nlohmann::json::parse(r.output);
  EXPECT_EQ(report["issues"]["numErrors"], 0) << r.output;
  EXPECT_EQ(report["issues"]["numWarnings"], 0) << r.output;
}

std::vector<std::vector<double>> read_csv(const std::string& file, std::string* header) {
  std::ifstream in(file);
  std::getline(in, *header);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(cell.empty() ? NAN : std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

TEST_F(BakeCli, VertexBakeWritesEveryFormat) {
  const auto r = run_obscura("bake builtin:cornell-box --rays 32 --ao -o " + path("v.csv") + " -o " + path("v.ply") +
                             " -o " + path("v.glb") + " -o " + path("v.json") + " --preview " + path("p.png"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("Mrays/s"), std::string::npos) << r.output;
  std::string header;
  const auto rows = read_csv(path("v.csv"), &header);
  EXPECT_EQ(header, "x,y,z,nx,ny,nz,r,g,b,ao");
  const nlohmann::json summary = nlohmann::json::parse(std::ifstream(path("v.json")));
  ASSERT_EQ(rows.size(), summary["elements"].get<size_t>());
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 10u);
    for (double v : row) ASSERT_TRUE(std::isfinite(v));
    for (int c = 6; c < 10; ++c) ASSERT_GE(row[c], 0.0);
  }
  for (const char* key : {"elements", "rays", "seconds", "Rave", "IA", "settings", "dmax"})
    EXPECT_TRUE(summary.contains(key)) << key;
  EXPECT_GT(summary["rays"].get<double>(), 0);
  std::ifstream ply(path("v.ply"), std::ios::binary);
  std::string magic;
  std::getline(ply, magic);
  EXPECT_EQ(magic, "ply");
  const obscura::Image preview = obscura::read_png(path("p.png"));
  EXPECT_EQ(preview.width, 800);
  expect_valid_gltf(path("v.glb"));
}

TEST_F(BakeCli, PatchAndAtlasGlbPassTheValidator) {
  auto r = run_obscura("bake builtin:cornell-box --target patch --rays 8 --patch-size 0.1 -o " + path("p.glb") +
                       " -o " + path("p.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_valid_gltf(path("p.glb"));
  r = run_obscura("bake builtin:cornell-box --target atlas --resolution 128 --rays 8 --ao -o " + path("a.glb") +
                  " -o " + path("a.exr") + " -o " + path("a.png") + " --png-depth 16 --stats-json " + path("s.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_valid_gltf(path("a.glb"));
  const obscura::Image exr = obscura::read_exr(path("a.exr"));
  EXPECT_EQ(exr.width, 128);
  EXPECT_NE(exr.find("obscurance"), nullptr);
  EXPECT_NE(exr.find("ao"), nullptr);
  EXPECT_NE(exr.find("valid"), nullptr);
  const nlohmann::json stats = nlohmann::json::parse(std::ifstream(path("s.json")));
  EXPECT_GT(stats["atlas"]["charts"].get<int>(), 6);
}

TEST_F(BakeCli, BadRequestsFailBeforeBakingAndWriteNothing) {
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {"--target atlas -o " + path("x.csv"), "atlas goes to"},
      {"--target vertex -o " + path("x.exr"), "need --target atlas"},
      {"-o " + path("x.obj"), "unknown output format"},
      {"--rays 0 -o " + path("x.csv"), "--rays"},
      {"--objects nosuch -o " + path("x.csv"), "no object named 'nosuch'"},
      {"--resume -o " + path("x.csv"), "needs --checkpoint"},
      {"--checkpoint " + path("none.ckpt") + " --resume -o " + path("x.csv"), "nothing to resume"},
      {"--target atlas --resolution 64 --texels-per-unit 10 -o " + path("x.exr"), "not both"},
      {"", "nothing to write"},
  };
  for (const Case& c : cases) {
    const auto r = run_obscura("bake builtin:cornell-box " + c.args);
    EXPECT_EQ(r.exit_code, 1) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_EQ(file_count(), 0u) << c.args;
  }
}

TEST_F(BakeCli, AnOutputThatCannotBeWrittenIsASystemErrorBeforeBaking) {
  // tests/cli/output_check_test.cpp tries every kind of unwritable path; here the bake's message.
  const auto r = run_obscura("bake builtin:cornell-box -o " + path("missing/x.csv"));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("missing/x.csv: cannot write: No such file or directory"), std::string::npos) << r.output;
  EXPECT_EQ(file_count(), 0u);
}

TEST_F(BakeCli, ResumeRefusesAFileThatIsNotACheckpoint) {
  // Interrupting and resuming are tested on the library (bake_test); here the command's message.
  std::ofstream(path("bogus.ckpt")) << "not a checkpoint";
  const auto r = run_obscura("bake builtin:cornell-box --checkpoint " + path("bogus.ckpt") + " --resume -o " +
                             path("x.csv"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("not an obscura bake checkpoint"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("x.csv")));
}

}  // namespace
