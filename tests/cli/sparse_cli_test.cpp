// `render --sparse` and `bake --target atlas --sparse` end to end: the sparse figures reach the
// stderr summary and the JSON, and flags that do not fit are clear errors before any work.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "image/image_io.h"
#include "support/scratch_dir_test.h"
#include "support/command.h"

namespace fs = std::filesystem;

namespace {

using Result = obscura::testing::CommandResult;
Result run(const std::string& args) { return obscura::testing::run_obscura(args); }

class SparseCli : public obscura::testing::ScratchDirTest {
 protected:
  SparseCli() : ScratchDirTest("sparse_cli") {}
};

TEST_F(SparseCli, RenderReportsTheSparsePass) {
  const Result r = run("render builtin:cornell-box --width 96 --height 72 --spp 4 --sparse --sparse-spacing 4 -o " +
                       path("s.exr") + " --stats-json " + path("s.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("obscura: sparse:"), std::string::npos) << r.output;
  const auto stats = nlohmann::json::parse(std::ifstream(path("s.json")));
  ASSERT_TRUE(stats.contains("sparse")) << stats.dump(2);
  EXPECT_GT(stats["sparse"]["interpolated"].get<uint64_t>(), 0u);
  EXPECT_GT(stats["sparse"]["lookups"].get<uint64_t>(), 0u);
  EXPECT_LT(stats["sparse"]["obscurance_rays"].get<uint64_t>(), stats["sparse"]["dense_obscurance_rays"].get<uint64_t>());
  EXPECT_GT(stats["sparse"]["rmse"].get<double>(), 0);
  EXPECT_EQ(stats["settings"]["obscurance"]["sparse"]["spacing"].get<uint32_t>(), 4u);
  const obscura::Image exr = obscura::read_image(path("s.exr"));
  EXPECT_NE(exr.find("sparse"), nullptr);
}

TEST_F(SparseCli, AtlasBakeReportsTheSparsePass) {
  const Result r = run("bake builtin:cornell-box --target atlas --resolution 96 --rays 16 --sparse -o " + path("l.exr") +
                       " -o " + path("l.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("obscura: sparse:"), std::string::npos) << r.output;
  const auto summary = nlohmann::json::parse(std::ifstream(path("l.json")));
  ASSERT_TRUE(summary.contains("sparse")) << summary.dump(2);
  EXPECT_GT(summary["sparse"]["interpolated"].get<uint64_t>(), 0u);
  EXPECT_LT(summary["rays"].get<uint64_t>(), summary["sparse"]["dense_rays"].get<uint64_t>());
  EXPECT_TRUE(summary["settings"]["bake"].contains("sparse"));
}

TEST_F(SparseCli, FlagsThatDoNotFitAreClearErrors) {
  const std::string render = "render builtin:cornell-box --width 16 --height 12 --spp 1 -o " + path("x.png") + " ";
  struct Case {
    std::string args, names;
    int code;
  };
  const Case cases[] = {
      {render + "--sparse --integrator ao", "--sparse", 1},
      {render + "--sparse --integrator pathtrace", "obscurance integrator", 1},
      {render + "--sparse --adaptive --target-error 0.1", "--sparse", 1},
      {render + "--sparse --sparse-spacing 6", "--sparse-spacing", 1},
      {render + "--sparse --sparse-normal-tolerance 3", "--sparse-normal-tolerance", 1},
      {render + "--sparse-spacing 8", "--sparse", 2},  // a tolerance without --sparse
      {"bake builtin:cornell-box --target vertex --sparse -o " + path("x.json"), "--target atlas", 1},
      {"bake builtin:cornell-box --target patch --sparse -o " + path("x.json"), "--target atlas", 1},
      {"bake builtin:cornell-box --target atlas --sparse --ao -o " + path("x.exr"), "--ao", 1},
      {"bake builtin:cornell-box --target atlas --sparse --checkpoint " + path("c.bin") + " -o " + path("x.exr"),
       "--checkpoint", 1},
  };
  for (const Case& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.exit_code, c.code) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.names), std::string::npos) << c.args << "\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(path("x.png")));
  EXPECT_FALSE(fs::exists(path("x.exr")));
  EXPECT_FALSE(fs::exists(path("x.json")));
}

}  // namespace
