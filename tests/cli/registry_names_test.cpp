// The names the command accepts, lists in its help and the README shows come from the library's
// registries, so adding a kind (an integrator, a sampler, an exporter) needs no second list.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "bake/bake_exporters.h"
#include "bake/bake_settings.h"
#include "obscurance/falloff.h"
#include "obscurance/nondiffuse.h"
#include "render/integrator.h"
#include "render/settings.h"
#include "sampling/sampler.h"
#include "support/command.h"
#include "support/scratch_dir_test.h"

namespace fs = std::filesystem;
using obscura::testing::run_obscura;

namespace {

std::string join(const std::vector<std::string>& names, const std::string& separator) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : separator) + n;
  return out;
}

struct NamedOption {
  const char* command;  // where the option lives
  const char* option;
  std::vector<std::string> names;
};

std::vector<NamedOption> named_options() {
  return {{"render", "--integrator", obscura::integrator_names()},
          {"render", "--rho", obscura::falloff_names()},
          {"render", "--sampler", obscura::sampler_names()},
          {"render", "--nondiffuse", obscura::nondiffuse_policy_names()},
          {"render", "--ambient", obscura::ambient_mode_names()},
          {"bake", "--target", obscura::bake_target_names()},
          {"bake", "--rho", obscura::falloff_names()},
          {"bake", "--sampler", obscura::sampler_names()},
          {"probe", "--nondiffuse", obscura::nondiffuse_policy_names()},
          {"study samplers", "--rho", obscura::falloff_names()},
          {"study sparse", "--sampler", obscura::sampler_names()}};
}

// The registries are not empty and their names are distinct: a test of the lists the others use.
TEST(RegistryNames, EveryRegistryHasDistinctNames) {
  for (const NamedOption& o : named_options()) {
    ASSERT_FALSE(o.names.empty()) << o.option;
    for (size_t i = 0; i < o.names.size(); ++i)
      for (size_t j = i + 1; j < o.names.size(); ++j) EXPECT_NE(o.names[i], o.names[j]) << o.option;
  }
}

// Every registered name is accepted, and its help lists them all (CLI11 prints the IsMember set
// as {a,b,c}).
TEST(RegistryNames, HelpListsEveryRegisteredName) {
  for (const NamedOption& o : named_options()) {
    const auto help = run_obscura(std::string(o.command) + " --help");
    ASSERT_EQ(help.exit_code, 0) << help.output;
    EXPECT_NE(help.output.find("{" + join(o.names, ",") + "}"), std::string::npos)
        << o.command << " " << o.option << ":\n" << help.output;
  }
}

// A name outside the registry is a usage error listing the registered ones.
TEST(RegistryNames, AnUnknownNameIsRefusedWithTheList) {
  for (const NamedOption& o : named_options()) {
    const auto r = run_obscura(std::string(o.command) + " builtin:cornell-box " + o.option + " no-such-kind");
    EXPECT_EQ(r.exit_code, 2) << o.command << " " << o.option << ": " << r.output;
    for (const std::string& name : o.names) EXPECT_NE(r.output.find(name), std::string::npos) << r.output;
  }
}

// The README's command synopsis shows each list as `--option a|b|c`, in registry order.
TEST(RegistryNames, ReadmeSynopsisMatchesTheRegistries) {
  const fs::path readme = fs::path(OBSCURA_TEST_DATA).parent_path().parent_path() / "README.md";
  std::ifstream in(readme);
  ASSERT_TRUE(in) << readme;
  std::stringstream text;
  text << in.rdbuf();
  for (const NamedOption& o : named_options()) {
    if (std::string(o.command).starts_with("study")) continue;  // the synopsis shows these once, under render
    const std::string shown = std::string(o.option) + " " + join(o.names, "|");
    EXPECT_NE(text.str().find(shown), std::string::npos) << "README.md does not show '" << shown << "'";
  }
}

// docs/scene-format.md lists the names a scene's settings blocks take as (`a`, `b`, `c`).
TEST(RegistryNames, SceneFormatListsMatchTheRegistries) {
  const fs::path doc = fs::path(OBSCURA_TEST_DATA).parent_path().parent_path() / "docs" / "scene-format.md";
  std::ifstream in(doc);
  ASSERT_TRUE(in) << doc;
  std::stringstream text;
  text << in.rdbuf();
  const struct {
    const char* key;
    std::vector<std::string> names;
  } lists[] = {{"integrator", obscura::integrator_names()},
               {"sampler", obscura::sampler_names()},
               {"rho", obscura::falloff_names()}};
  for (const auto& l : lists) {
    const std::string shown = "`" + std::string(l.key) + "` (`" + join(l.names, "`, `") + "`)";
    EXPECT_NE(text.str().find(shown), std::string::npos) << "docs/scene-format.md does not show " << shown;
  }
}

// Each command's help names the default sampler the settings give it (RenderSettings' own, the
// bake's kDefaultBakeSampler), not one written into the command.
TEST(RegistryNames, HelpNamesTheSettingsDefaultSampler) {
  const struct {
    const char* command;
    std::string shown;
  } defaults[] = {{"render", "(default " + obscura::RenderSettings{}.sampler + ")"},
                  {"probe", "(default " + obscura::RenderSettings{}.sampler + ")"},
                  {"bake", "(default " + std::string(obscura::kDefaultBakeSampler) + ")"},
                  {"study sparse", "else " + obscura::RenderSettings{}.sampler + ")"}};
  for (const auto& d : defaults) {
    const auto help = run_obscura(std::string(d.command) + " --help");
    ASSERT_EQ(help.exit_code, 0) << help.output;
    EXPECT_NE(help.output.find(d.shown), std::string::npos) << d.command << ": no '" << d.shown << "' in\n" << help.output;
  }
}

class RegistryScene : public obscura::testing::ScratchDirTest {
 protected:
  RegistryScene() : ScratchDirTest("registry_names") {}
  // A floor and a box, with `render` as the scene's render block.
  std::string scene_with_render_block(const std::string& render) const {
    return write("scene.json", R"({"version": 1, "materials": {"grey": {"color": [0.5, 0.5, 0.5]}},
      "objects": [{"name": "floor", "quad": {"corner": [-1, 0, -1], "edge_u": [0, 0, 2], "edge_v": [2, 0, 0]}, "material": "grey"},
                  {"name": "box", "box": {"min": [-0.2, 0, -0.2], "max": [0.2, 0.4, 0.2]}, "material": "grey"}],
      "render": )" + render + "}");
  }
};

// `study sparse` uses the sampler of the scene's render settings unless --sampler names one, and
// RenderSettings' default when the scene names none, as render does: every registered sampler
// named by a scene must be the one the study reports using.
TEST_F(RegistryScene, StudySparseTakesTheScenesSampler) {
  std::vector<std::pair<std::string, std::string>> cases;  // render block, sampler expected
  cases.push_back({"{}", obscura::RenderSettings{}.sampler});
  for (const std::string& name : obscura::sampler_names()) cases.push_back({R"({"sampler": ")" + name + "\"}", name});
  for (const auto& [block, expected] : cases) {
    const std::string scene = scene_with_render_block(block);
    const auto r = run_obscura("study sparse " + scene + " --resolution 16x12 --obs-rays 4 --validation 8 --out " +
                               path("study"));
    ASSERT_EQ(r.exit_code, 0) << block << "\n" << r.output;
    EXPECT_NE(r.output.find("4 " + expected + " rays per estimate"), std::string::npos) << block << "\n" << r.output;
  }
  // --sampler still wins over the scene's.
  const std::string scene = scene_with_render_block(R"({"sampler": "random"})");
  const auto r = run_obscura("study sparse " + scene + " --resolution 16x12 --obs-rays 4 --validation 8 --sampler r2 --out " +
                             path("study"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("4 r2 rays per estimate"), std::string::npos) << r.output;
}

// The render summary states the obscurance rays per hit for the integrator kinds that the
// registry says cast them, and those are the kinds whose renders count obscurance rays.
TEST_F(RegistryScene, RenderSummaryFollowsTheIntegratorKind) {
  static const std::regex counted("obscurance ([0-9.]+[kM]?),");
  for (const std::string& name : obscura::integrator_names()) {
    const auto r = run_obscura("render builtin:cornell-box --width 8 --height 8 --spp 1 --obs-rays 3 --integrator " +
                               name + " -o " + path(name + ".png"));
    ASSERT_EQ(r.exit_code, 0) << name << "\n" << r.output;
    const bool casts = obscura::integrator_casts_obscurance_rays(name);
    EXPECT_EQ(r.output.find(", 3 obscurance rays") != std::string::npos, casts) << name << "\n" << r.output;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(r.output, m, counted)) << name << "\n" << r.output;
    EXPECT_EQ(m[1] != "0", casts) << name << " counted " << m[1] << " obscurance rays\n" << r.output;
  }
}

// The bake's formats: one exporter per extension, each holding some target, and every one of
// them accepted by the command for the targets it holds and refused (before baking) otherwise.
TEST(RegistryNames, BakeOutputsFollowTheExporterTable) {
  const fs::path dir = fs::temp_directory_path() / ("obscura_registry_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const obscura::BakeExporter& e : obscura::bake_exporters()) {
    EXPECT_TRUE(e.per_element || e.atlas) << e.extension;
    EXPECT_EQ(&obscura::bake_exporter_for("x" + std::string(e.extension), e.atlas ? obscura::BakeTarget::Atlas
                                                                                    : obscura::BakeTarget::Vertex),
              &e);
    for (const std::string& target : obscura::bake_target_names()) {
      const bool atlas = target == "atlas";
      const std::string out = (dir / ("b_" + target + e.extension)).string();
      const auto r = run_obscura("bake builtin:cornell-box --rays 4 --target " + target +
                                 " --resolution 32 --patch-size 0.2 -o " + out);
      if (atlas ? e.atlas : e.per_element) {
        EXPECT_EQ(r.exit_code, 0) << target << " " << e.extension << ": " << r.output;
        EXPECT_TRUE(fs::exists(out)) << out;
      } else {
        EXPECT_EQ(r.exit_code, 1) << target << " " << e.extension << ": " << r.output;
        EXPECT_FALSE(fs::exists(out)) << out;
      }
    }
  }
  fs::remove_all(dir);
}

}  // namespace
