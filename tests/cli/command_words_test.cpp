// The words a newcomer types: a mistyped command gets a suggestion, file formats are chosen
// whatever the case of the extension, a render without -o says where it wrote, a preview is a
// PNG, and diff of two images with no layer in common is an error rather than an empty table.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "image/image_io.h"
#include "support/scratch_dir_test.h"
#include "support/command.h"

namespace fs = std::filesystem;
using obscura::testing::CommandResult;
using obscura::testing::run_command;
using obscura::testing::run_obscura;

namespace {

class CommandWords : public obscura::testing::ScratchDirTest {
 protected:
  CommandWords() : ScratchDirTest("command_words") {}
};

TEST_F(CommandWords, MistypedCommandSuggestsTheNearest) {
  struct Case {
    std::string typed, suggested;
  };
  for (const Case& c : {Case{"rendr builtin:cornell-box", "render"}, Case{"bkae builtin:cornell-box", "bake"},
                        Case{"infoo builtin:cornell-box", "info"}, Case{"study samplrs builtin:cornell-box", "study samplers"},
                        Case{"studdy sparse", "study"}}) {
    const CommandResult r = run_obscura(c.typed);
    EXPECT_EQ(r.exit_code, 2) << c.typed << "\n" << r.output;
    EXPECT_NE(r.output.find("did you mean '" + c.suggested + "'?"), std::string::npos) << c.typed << "\n" << r.output;
  }
  const CommandResult far = run_obscura("xyzzy");
  EXPECT_EQ(far.exit_code, 2) << far.output;
  EXPECT_EQ(far.output.find("did you mean"), std::string::npos) << far.output;
  EXPECT_NE(far.output.find("render, bake"), std::string::npos) << "lists the commands: " << far.output;
  EXPECT_EQ(run_obscura("--help").exit_code, 0);
  EXPECT_EQ(run_obscura("render --help").exit_code, 0);
}

TEST_F(CommandWords, RenderWithoutOutputSaysWhereItWrote) {
  const CommandResult r = run_command("cd " + dir_.string() + " && " + obscura::testing::obscura_binary(),
                                      "render builtin:cornell-box --width 8 --height 8 --spp 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("wrote " + path("render.png")), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(path("render.png")));
}

TEST_F(CommandWords, ExtensionsAreCaseInsensitive) {
  const CommandResult render =
      run_obscura("render builtin:cornell-box --width 8 --height 6 --spp 1 -o " + path("A.PNG") + " -o " + path("A.Exr"));
  ASSERT_EQ(render.exit_code, 0) << render.output;
  EXPECT_EQ(obscura::read_image(path("A.PNG")).width, 8);
  EXPECT_NE(obscura::read_image(path("A.Exr")).find("obscurance"), nullptr) << "the EXR holds every AOV";
  const CommandResult diff = run_obscura("diff " + path("A.Exr") + " " + path("A.Exr"));
  EXPECT_EQ(diff.exit_code, 0) << diff.output;
  const CommandResult bake = run_obscura("bake builtin:cornell-box --rays 4 -o " + path("B.GLB") + " -o " + path("B.CSV") +
                                         " -o " + path("B.Json") + " --preview " + path("P.PNG"));
  ASSERT_EQ(bake.exit_code, 0) << bake.output;
  for (const char* f : {"B.GLB", "B.CSV", "B.Json", "P.PNG"}) EXPECT_TRUE(fs::exists(path(f))) << f;
  const CommandResult atlas = run_obscura("bake builtin:cornell-box --rays 4 --target atlas --resolution 32 -o " +
                                          path("L.EXR") + " -o " + path("L.PNG"));
  ASSERT_EQ(atlas.exit_code, 0) << atlas.output;
  // Scene and mesh files.
  std::ofstream(path("S.JSON")) << R"({"version": 1, "objects": [{"mesh": "T.OBJ"}]})";
  std::ofstream(path("T.OBJ")) << "v 0 0 0\nv 1 0 0\nv 0 0 1\nf 1 2 3\n";
  std::ofstream(path("T.PLY")) << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                  "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                  "end_header\n0 0 0\n1 0 0\n0 0 1\n3 0 1 2\n";
  for (const char* scene : {"S.JSON", "T.OBJ", "T.PLY"}) {
    const CommandResult r = run_obscura("info " + path(scene) + " --json --lightshot-paths 100");
    EXPECT_EQ(r.exit_code, 0) << scene << ": " << r.output;
    EXPECT_NE(r.output.find("\"triangles\": 1"), std::string::npos) << scene << ": " << r.output;
  }
}

TEST_F(CommandWords, PreviewIsAPng) {
  const CommandResult r = run_obscura("bake builtin:cornell-box --rays 4 -o " + path("b.csv") + " --preview " + path("p.jpg"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("p.jpg"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("p.jpg")));
  EXPECT_FALSE(fs::exists(path("b.csv"))) << "refused before the bake";
}

TEST_F(CommandWords, DiffWithNoLayerInCommonIsAnError) {
  // Two layers each (single-layer images are compared whatever their names).
  const auto image = [](const char* x, const char* y) {
    obscura::Image img(4, 3);
    img.add_layer(x);
    img.add_layer(y);
    return img;
  };
  obscura::write_exr(path("ab.exr"), image("final", "obscurance"));
  obscura::write_exr(path("cd.exr"), image("diffuse", "direct"));
  const CommandResult r = run_obscura("diff " + path("ab.exr") + " " + path("cd.exr"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("no layer in common"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("final, obscurance"), std::string::npos) << "names the layers: " << r.output;
  const CommandResult json = run_obscura("diff " + path("ab.exr") + " " + path("cd.exr") + " --json");
  EXPECT_EQ(json.exit_code, 1) << json.output;
  EXPECT_EQ(run_obscura("diff " + path("ab.exr") + " " + path("ab.exr")).exit_code, 0);
}

}  // namespace
