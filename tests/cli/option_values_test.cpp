// Every numeric option of every command, tried with NaN, infinity, negative, zero and huge values:
// each either works (exit 0) or is refused with a message naming the option, as a usage error
// (exit 2: not a number of the option's kind) or as a value out of range (exit 1). Scene files'
// settings blocks get the same range checks, naming the file and the key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/command.h"
#include "support/scratch_dir_test.h"

namespace fs = std::filesystem;
using obscura::testing::CommandResult;
using obscura::testing::run_obscura;

namespace {

enum Outcome { kWorks = 0, kOutOfRange = 1, kNotANumber = 2 };

struct Try {
  std::string option;  // the option under test, as the message must name it
  std::string value;
  Outcome outcome;
  std::string extra = {};  // other options the case needs (--adaptive, --target atlas)
};

class OptionValues : public obscura::testing::ScratchDirTest {
 protected:
  OptionValues() : ScratchDirTest("option_values") {}

  // Runs `base` + each case. `base` is a command and "--option value" pairs, of which those the
  // case gives itself are left out (an option given twice is a usage error of its own); DIR
  // stands for the test folder.
  void check_all(const std::string& base, const std::vector<Try>& tries) {
    std::vector<std::string> words;
    std::istringstream in(base);
    for (std::string w; in >> w;) words.push_back(w == "DIR" || w.starts_with("DIR/") ? dir_.string() + w.substr(3) : w);
    for (const Try& t : tries) {
      std::string args;
      for (size_t i = 0; i < words.size(); ++i) {
        const bool option = words[i].starts_with("-") && i + 1 < words.size();
        if (option && (words[i] == t.option || (" " + t.extra + " ").find(" " + words[i] + " ") != std::string::npos)) {
          ++i;  // the case gives this one
          continue;
        }
        args += words[i] + " ";
      }
      std::string extra = t.extra;
      for (size_t at = extra.find("DIR"); at != std::string::npos; at = extra.find("DIR")) extra.replace(at, 3, dir_.string());
      args += extra + " " + t.option + " " + t.value;
      const CommandResult r = run_obscura(args);
      EXPECT_EQ(r.exit_code, int(t.outcome)) << args << "\n" << r.output;
      if (t.outcome != kWorks) {
        EXPECT_NE(r.output.find(t.option), std::string::npos) << "the message names the option: " << args << "\n"
                                                              << r.output;
        EXPECT_NE(r.output.find("error"), std::string::npos) << args << "\n" << r.output;
        EXPECT_EQ(r.output.find("internal error"), std::string::npos) << args << "\n" << r.output;
      }
    }
  }
};

const std::string kRender = "render builtin:cornell-box --width 8 --height 8 --spp 1 -o DIR/r.png";

TEST_F(OptionValues, RenderCounts) {
  check_all(kRender, {
      {"--spp", "nan", kNotANumber}, {"--spp", "-3", kNotANumber}, {"--spp", "0", kOutOfRange},
      {"--spp", "1.5", kNotANumber}, {"--spp", "99999999999", kNotANumber}, {"--spp", "2", kWorks},
      {"--obs-rays", "-1", kNotANumber}, {"--obs-rays", "0", kOutOfRange}, {"--obs-rays", "2000000", kOutOfRange},
      {"--obs-rays", "inf", kNotANumber}, {"--obs-rays", "3", kWorks},
      {"--threads", "-1", kNotANumber}, {"--threads", "0", kWorks}, {"--threads", "100000", kOutOfRange},
      {"--width", "0", kOutOfRange}, {"--width", "-8", kNotANumber}, {"--width", "40000", kOutOfRange},
      {"--width", "nan", kNotANumber}, {"--height", "0", kOutOfRange}, {"--height", "40000", kOutOfRange},
      {"--width", "16384", kOutOfRange, "--height 16385"},  // 2^28 pixels and one row
      {"--max-depth", "0", kOutOfRange}, {"--max-depth", "2000", kOutOfRange}, {"--max-depth", "-1", kNotANumber},
      {"--max-depth", "1", kWorks},
      {"--seed", "-1", kNotANumber}, {"--seed", "nan", kNotANumber}, {"--seed", "1.5", kNotANumber},
      {"--seed", "18446744073709551616", kNotANumber}, {"--seed", "18446744073709551615", kWorks},
      {"--seed", "0", kWorks},
  });
}

TEST_F(OptionValues, RenderReals) {
  check_all(kRender, {
      {"--exposure", "nan", kNotANumber}, {"--exposure", "inf", kNotANumber}, {"--exposure", "-inf", kNotANumber},
      {"--exposure", "1000", kOutOfRange}, {"--exposure", "-1000", kOutOfRange}, {"--exposure", "1e40", kNotANumber},
      {"--exposure", "-3", kWorks}, {"--exposure", "0", kWorks}, {"--exposure", "64", kWorks},
      {"--dmax", "nan", kNotANumber}, {"--dmax", "inf", kNotANumber}, {"--dmax", "-1", kOutOfRange},
      {"--dmax", "0", kOutOfRange}, {"--dmax", "1e30", kWorks},
      {"--ao-distance", "nan", kNotANumber, "--integrator ao"}, {"--ao-distance", "-1", kOutOfRange, "--integrator ao"},
      {"--ao-distance", "0", kWorks, "--integrator ao"}, {"--ao-distance", "1e30", kWorks, "--integrator ao"},
      {"--translucent-occluder", "nan", kNotANumber}, {"--translucent-occluder", "-1", kOutOfRange},
      {"--translucent-occluder", "2", kOutOfRange}, {"--translucent-occluder", "0", kWorks},
      {"--translucent-occluder", "1", kWorks},
  });
}

TEST_F(OptionValues, RenderAmbientTerm) {
  check_all(kRender, {
      {"--ambient-intensity", "nan", kNotANumber}, {"--ambient-intensity", "inf", kNotANumber},
      {"--ambient-intensity", "1,nan,1", kNotANumber}, {"--ambient-intensity", "1,2", kNotANumber},
      {"--ambient-intensity", "-1", kOutOfRange}, {"--ambient-intensity", "1,-0.5,1", kOutOfRange},
      {"--ambient-intensity", "0", kWorks}, {"--ambient-intensity", "0.2,0.3,0.4", kWorks},
      {"--ambient-intensity", "1e30", kWorks},
      {"--average-reflectivity", "nan", kNotANumber}, {"--average-reflectivity", "-0.1", kOutOfRange},
      {"--average-reflectivity", "0", kWorks}, {"--average-reflectivity", "0.5,0.5,0.5", kWorks},
      {"--lightshot-paths", "0", kOutOfRange, "--ambient lightshot"},
      {"--lightshot-paths", "-1", kNotANumber, "--ambient lightshot"},
      {"--lightshot-paths", "nan", kNotANumber, "--ambient lightshot"},
      {"--lightshot-paths", "99999999999", kNotANumber, "--ambient lightshot"},
      {"--lightshot-paths", "50", kWorks, "--ambient lightshot"},
      {"--vpls", "0", kOutOfRange, "--expand-direct --lightshot-paths 100"},
      {"--vpls", "-1", kNotANumber, "--expand-direct"},
      {"--vpls", "4000000000", kWorks, "--expand-direct --lightshot-paths 100"},  // at most one per path
      {"--vpl-samples", "0", kWorks, "--expand-direct --lightshot-paths 100"},   // 0: every VPL
      {"--vpl-samples", "-1", kNotANumber, "--expand-direct"},
  });
}

// Above 1 is allowed (a what-if) but warned about, naming the option.
TEST_F(OptionValues, AverageReflectivityAboveOneWarns) {
  const CommandResult r = run_obscura("render builtin:cornell-box --width 8 --height 8 --spp 1 -o " + path("r.png") +
                                      " --average-reflectivity 1.5");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: --average-reflectivity: a reflectivity above 1"), std::string::npos) << r.output;
  const CommandResult fine = run_obscura("render builtin:cornell-box --width 8 --height 8 --spp 1 -o " + path("r.png") +
                                         " --average-reflectivity 0.9");
  EXPECT_EQ(fine.output.find("warning"), std::string::npos) << fine.output;
}

TEST_F(OptionValues, RenderAdaptiveAndSparse) {
  check_all(kRender, {
      {"--target-error", "nan", kNotANumber, "--adaptive"}, {"--target-error", "inf", kNotANumber, "--adaptive"},
      {"--target-error", "-1", kOutOfRange, "--adaptive"}, {"--target-error", "0", kOutOfRange, "--adaptive"},
      {"--target-error", "1e30", kWorks, "--adaptive"},
      {"--max-rays", "-1", kNotANumber, "--adaptive --target-error 0.1"},
      {"--max-rays", "0", kOutOfRange, "--adaptive --target-error 0.1"},
      {"--max-rays", "4", kOutOfRange, "--adaptive --target-error 0.1"},  // below --obs-rays 5
      {"--max-rays", "99999999", kOutOfRange, "--adaptive --target-error 0.1"},
      {"--max-rays", "20", kWorks, "--adaptive --target-error 0.1"},
      {"--sparse-spacing", "0", kOutOfRange, "--sparse"}, {"--sparse-spacing", "3", kOutOfRange, "--sparse"},
      {"--sparse-spacing", "2048", kOutOfRange, "--sparse"}, {"--sparse-spacing", "-2", kNotANumber, "--sparse"},
      {"--sparse-spacing", "2", kWorks, "--sparse"},
      {"--sparse-normal-tolerance", "nan", kNotANumber, "--sparse"},
      {"--sparse-normal-tolerance", "-1", kOutOfRange, "--sparse"},
      {"--sparse-normal-tolerance", "3", kOutOfRange, "--sparse"},
      {"--sparse-normal-tolerance", "0", kWorks, "--sparse"},
      {"--sparse-distance-tolerance", "inf", kNotANumber, "--sparse"},
      {"--sparse-distance-tolerance", "-1", kOutOfRange, "--sparse"},
      {"--sparse-distance-tolerance", "0", kWorks, "--sparse"},
      {"--sparse-value-tolerance", "nan", kNotANumber, "--sparse"},
      {"--sparse-value-tolerance", "-1", kOutOfRange, "--sparse"},
      {"--sparse-value-tolerance", "1e30", kWorks, "--sparse"},
      {"--sparse-validation", "-1", kNotANumber, "--sparse"}, {"--sparse-validation", "0", kWorks, "--sparse"},
      {"--sparse-validation", "4000000000", kWorks, "--sparse"},  // at most every interpolated pixel
  });
}

const std::string kBake = "bake builtin:cornell-box --rays 4 -o DIR/b.csv";
const std::string kAtlas = "bake builtin:cornell-box --rays 4 --target atlas -o DIR/b.exr";

TEST_F(OptionValues, BakeVertexAndPatch) {
  check_all(kBake, {
      {"--rays", "0", kOutOfRange}, {"--rays", "-1", kNotANumber}, {"--rays", "nan", kNotANumber},
      {"--rays", "2000000", kOutOfRange}, {"--rays", "8", kWorks},
      {"--patch-size", "0", kOutOfRange, "--target patch"}, {"--patch-size", "-1", kOutOfRange, "--target patch"},
      {"--patch-size", "nan", kNotANumber, "--target patch"}, {"--patch-size", "inf", kNotANumber, "--target patch"},
      {"--patch-size", "1e30", kWorks, "--target patch"},  // one patch per triangle
      {"--patch-size", "1e-9", kOutOfRange, "--target patch"},  // more patches than memory holds
      {"--target-error", "nan", kNotANumber, "--adaptive"}, {"--target-error", "-1", kOutOfRange, "--adaptive"},
      {"--target-error", "0", kOutOfRange, "--adaptive"}, {"--target-error", "0.5", kWorks, "--adaptive"},
      {"--max-rays", "2", kOutOfRange, "--adaptive --target-error 0.1"},
      {"--max-rays", "99999999", kOutOfRange, "--adaptive --target-error 0.1"},
      {"--max-rays", "-1", kNotANumber, "--adaptive --target-error 0.1"},
      {"--checkpoint-interval", "nan", kNotANumber, "--checkpoint DIR/c.ckpt"},
      {"--checkpoint-interval", "inf", kNotANumber, "--checkpoint DIR/c.ckpt"},
      {"--checkpoint-interval", "-1", kOutOfRange, "--checkpoint DIR/c.ckpt"},
      {"--checkpoint-interval", "0", kWorks, "--checkpoint DIR/c.ckpt"},
      {"--threads", "100000", kOutOfRange}, {"--threads", "-1", kNotANumber}, {"--threads", "1", kWorks},
      {"--seed", "-1", kNotANumber}, {"--dmax", "nan", kNotANumber}, {"--dmax", "-2", kOutOfRange},
  });
}

TEST_F(OptionValues, BakeAtlas) {
  check_all(kAtlas, {
      {"--resolution", "0", kOutOfRange}, {"--resolution", "-1", kOutOfRange}, {"--resolution", "20000", kOutOfRange},
      {"--resolution", "nan", kNotANumber}, {"--resolution", "1.5", kNotANumber},
      {"--resolution", "99999999999", kNotANumber}, {"--resolution", "48", kWorks},
      {"--texels-per-unit", "0", kOutOfRange}, {"--texels-per-unit", "-1", kOutOfRange},
      {"--texels-per-unit", "nan", kNotANumber}, {"--texels-per-unit", "inf", kNotANumber},
      {"--texels-per-unit", "1e9", kOutOfRange}, {"--texels-per-unit", "60", kWorks},
      {"--padding", "-1", kOutOfRange, "--resolution 48"}, {"--padding", "65", kOutOfRange, "--resolution 48"},
      {"--padding", "nan", kNotANumber, "--resolution 48"}, {"--padding", "0", kWorks, "--resolution 48"},
      {"--invalid-probe-rays", "-1", kNotANumber, "--resolution 48"},
      {"--invalid-probe-rays", "100000", kOutOfRange, "--resolution 48"},
      {"--invalid-probe-rays", "0", kWorks, "--resolution 48"},
      {"--png-depth", "12", kOutOfRange, "--resolution 48 -o DIR/b.png"},
      {"--png-depth", "-8", kOutOfRange, "--resolution 48 -o DIR/b.png"},
      {"--png-depth", "nan", kNotANumber, "--resolution 48 -o DIR/b.png"},
      {"--png-depth", "16", kWorks, "--resolution 48 -o DIR/b.png"},
  });
}

TEST_F(OptionValues, ProbeAndInfo) {
  check_all("probe builtin:cornell-box --point 0.278,0,0.28 --normal 0,1,0", {
      {"--rays", "0", kOutOfRange}, {"--rays", "-1", kNotANumber}, {"--rays", "2000000", kOutOfRange},
      {"--rays", "16", kWorks}, {"--seed", "-1", kNotANumber}, {"--dmax", "inf", kNotANumber},
  });
  check_all("probe builtin:cornell-box --rays 16 --normal 0,1,0", {
      {"--point", "nan,0,0", kNotANumber}, {"--point", "1,2", kNotANumber}, {"--point", "1,inf,0", kNotANumber},
      {"--point", "1e30,0,0", kOutOfRange}, {"--point", "1e6,0,0", kWorks},
  });
  check_all("probe builtin:cornell-box --rays 16 --point 0.278,0,0.28", {
      {"--normal", "0,0,0", kOutOfRange}, {"--normal", "nan,1,0", kNotANumber},
      {"--normal", "0,1e30,0", kWorks}, {"--normal", "0,1e-30,0", kWorks},
  });
  check_all("info builtin:cornell-box --json", {
      {"--lightshot-paths", "0", kOutOfRange}, {"--lightshot-paths", "-1", kNotANumber},
      {"--lightshot-paths", "nan", kNotANumber}, {"--lightshot-paths", "100", kWorks},
  });
}

// A huge but legal normal gives the same answer as the unit one (it is normalised in double).
TEST_F(OptionValues, ProbeNormalisesAnyNormal) {
  const std::string base = "probe builtin:cornell-box --point 0.278,0,0.28 --rays 64 --normal ";
  const CommandResult unit = run_obscura(base + "0,1,0"), huge = run_obscura(base + "0,1e30,0");
  ASSERT_EQ(unit.exit_code, 0) << unit.output;
  ASSERT_EQ(huge.exit_code, 0) << huge.output;
  EXPECT_EQ(unit.output, huge.output);
}

TEST_F(OptionValues, Study) {
  check_all("study samplers builtin:cornell-box --resolution 8x6 --samples 4 --runs 2 --reference-rays 64 "
            "--samplers random --out DIR/s",
            {
                {"--samples", "0", kOutOfRange}, {"--samples", "-1", kNotANumber}, {"--samples", "4,nan", kNotANumber},
                {"--samples", "2000000", kOutOfRange}, {"--runs", "1", kOutOfRange}, {"--runs", "-1", kNotANumber},
                {"--reference-rays", "10", kOutOfRange}, {"--reference-rays", "2000000", kOutOfRange},
                {"--resolution", "0x6", kOutOfRange}, {"--resolution", "8x0", kOutOfRange},
                {"--resolution", "20000x10", kOutOfRange}, {"--resolution", "-8x6", kOutOfRange},
                {"--threads", "100000", kOutOfRange}, {"--dmax", "nan", kNotANumber}, {"--seed", "-1", kNotANumber},
                {"--seed", "7", kWorks},
            });
  check_all("study sparse builtin:cornell-box --resolution 16x12 --obs-rays 4 --out DIR/p",
            {
                {"--obs-rays", "0", kOutOfRange}, {"--obs-rays", "2000000", kOutOfRange},
                {"--obs-rays", "-1", kNotANumber}, {"--spacing", "3", kOutOfRange}, {"--spacing", "0", kOutOfRange},
                {"--normal-tolerance", "nan", kNotANumber}, {"--normal-tolerance", "3", kOutOfRange},
                {"--distance-tolerance", "-1", kOutOfRange}, {"--value-tolerance", "inf", kNotANumber},
                {"--validation", "-1", kNotANumber}, {"--resolution", "0x5", kOutOfRange},
                {"--threads", "100000", kOutOfRange}, {"--spacing", "4", kWorks},
            });
}

// A scene file's settings blocks get the options' checks, and the message names the file and key.
TEST_F(OptionValues, SceneFileBlocksNameFileAndKey) {
  struct Case {
    std::string block, key;
  };
  const std::vector<Case> cases = {
      {R"("render": {"spp": 0})", "/render/spp"},
      {R"("render": {"spp": -1})", "/render/spp"},
      {R"("render": {"spp": 2.5})", "/render/spp"},
      {R"("render": {"width": 0})", "/render/width"},
      {R"("render": {"threads": 100000})", "/render/threads"},
      {R"("render": {"ao_distance": -1})", "/render/ao_distance"},
      {R"("render": {"sampler": "sobel"})", "/render/sampler"},
      {R"("obscurance": {"dmax": -1})", "/obscurance/dmax"},
      {R"("obscurance": {"rays": 0})", "/obscurance/rays"},
      {R"("obscurance": {"translucent_occluder": 2})", "/obscurance/translucent_occluder"},
      {R"("obscurance": {"ambient_intensity": [1, -1, 1]})", "/obscurance/ambient_intensity"},
      {R"("obscurance": {"lightshot_paths": 0})", "/obscurance/lightshot_paths"},
      {R"("obscurance": {"rho": "cubic"})", "/obscurance/rho"},
      {R"("obscurance": {"sparse": {"spacing": 3}})", "/obscurance/sparse/spacing"},
  };
  for (const Case& c : cases) {
    std::ofstream(path("s.json")) << R"({"version": 1, )" << c.block
                                  << R"(, "objects": [{"quad": {"corner": [0,0,0], "edge_u": [1,0,0], "edge_v": [0,0,1]}}]})";
    for (const std::string& command : {std::string("render ") + path("s.json") + " -o " + path("x.png"),
                                       std::string("bake ") + path("s.json") + " -o " + path("x.csv")}) {
      const CommandResult r = run_obscura(command);
      EXPECT_EQ(r.exit_code, 1) << c.block << "\n" << r.output;
      EXPECT_NE(r.output.find(path("s.json") + ": key " + c.key), std::string::npos) << c.block << "\n" << r.output;
      EXPECT_FALSE(fs::exists(path("x.png")) || fs::exists(path("x.csv"))) << c.block;
    }
  }
  // Above 1 in the file is a warning naming the file and key.
  std::ofstream(path("s.json")) << R"({"version": 1, "obscurance": {"average_reflectivity": 1.2},
      "objects": [{"quad": {"corner": [0,0,0], "edge_u": [1,0,0], "edge_v": [0,0,1]}}]})";
  const CommandResult r = run_obscura("render " + path("s.json") + " --width 8 --height 8 --spp 1 -o " + path("x.png"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: " + path("s.json") + ": key /obscurance/average_reflectivity"), std::string::npos)
      << r.output;
}

}  // namespace
