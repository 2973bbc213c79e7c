// `obscura bake` end to end: every output format appears and reads back, the .glb files pass the
// Khronos glTF validator, and bad requests fail before any work with a clear message and no file.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "image/image_io.h"
#include "image/tone_map.h"
#include "scene/builtin_scenes.h"
#include "scene/scene_loader.h"
#include "support/command.h"
#include "support/gltf_checks.h"
#include "support/scratch_dir_test.h"

namespace fs = std::filesystem;
using obscura::testing::run_command;
using obscura::testing::run_obscura;

namespace {

class BakeCli : public obscura::testing::ScratchDirTest {
 protected:
  BakeCli() : ScratchDirTest("bake_cli") {}
  size_t file_count() const {
    size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++n;
    return n;
  }
};

using obscura::testing::expect_valid_gltf;
using obscura::testing::Glb;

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
  // The default local ambient term writes each vertex's IA beside W.
  EXPECT_EQ(header, "x,y,z,nx,ny,nz,r,g,b,ao,ia_r,ia_g,ia_b");
  const nlohmann::json summary = nlohmann::json::parse(std::ifstream(path("v.json")));
  ASSERT_EQ(rows.size(), summary["elements"].get<size_t>());
  EXPECT_EQ(summary["IA_source"], "local");
  double ia_min = 1e30, ia_max = 0;
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 13u);
    for (double v : row) ASSERT_TRUE(std::isfinite(v));
    for (int c = 6; c < 13; ++c) ASSERT_GE(row[c], 0.0);
    ia_min = std::min(ia_min, row[10]), ia_max = std::max(ia_max, row[10]);
  }
  EXPECT_GT(ia_max, 1.5 * ia_min) << "a local IA varies over the box";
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

std::string file_bytes(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Starts `obscura ARGS...` in the background with stdout and stderr going to `log`.
pid_t spawn_obscura(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    std::vector<char*> argv = {const_cast<char*>(OBSCURA_BINARY)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(OBSCURA_BINARY, argv.data());
    ::_exit(127);
  }
  return pid;
}

// A bake of few elements and many rays: 1 thread, seconds long, far longer than its checkpoint
// interval. Chunks follow the element count, so even ~100 vertices checkpoint element by element.
// About 1.4 s on one idle core (release build): long enough that the bake is still running well
// after its first save, with the checkpoint interval of 0.1 s below, on a fast machine too.
std::vector<std::string> slow_bake(const std::string& dir, const std::string& out, int threads) {
  return {"bake", "builtin:cornell-box", "--rays", "131072", "--ao", "--threads", std::to_string(threads),
          "-o", dir + "/" + out + ".csv", "-o", dir + "/" + out + ".ply"};
}

// Interrupts a slow bake once its first checkpoint is on disk (it must appear while the bake is
// still running: saves go by time, not by waves of chunks), then resumes it on another thread
// count: the outputs equal an uninterrupted bake's byte for byte.
void interrupt_and_resume(const std::string& dir, int signal) {
  const std::string ckpt = dir + "/bake.ckpt";
  std::vector<std::string> args = slow_bake(dir, "resumed", 1);
  for (const char* a : {"--checkpoint", ckpt.c_str(), "--checkpoint-interval", "0.1"}) args.push_back(a);
  const pid_t pid = spawn_obscura(args, dir + "/first.log");
  ASSERT_GT(pid, 0);
  const auto start = std::chrono::steady_clock::now();
  bool running = true;
  int status = 0;
  while (!fs::exists(ckpt)) {
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      running = false;
      break;
    }
    ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(120)) << "no checkpoint after 2 minutes";
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(running) << "the bake ended without writing a checkpoint\n" << file_bytes(dir + "/first.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(150));  // a save or so more, while the workers go on
  ::kill(pid, signal);
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  if (signal == SIGKILL) {
    ASSERT_TRUE(WIFSIGNALED(status));
  } else {
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 130) << file_bytes(dir + "/first.log");
  }
  ASSERT_TRUE(fs::exists(ckpt));
  EXPECT_FALSE(fs::exists(dir + "/resumed.csv")) << "an interrupted bake writes no output";

  std::string resume;
  for (const std::string& a : slow_bake(dir, "resumed", 2)) resume += a + " ";
  const auto r = run_obscura(resume + "--checkpoint " + ckpt + " --resume");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("elements came from the checkpoint"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(ckpt)) << "the checkpoint is removed once the outputs are written";

  std::string whole;
  for (const std::string& a : slow_bake(dir, "whole", 2)) whole += a + " ";
  const auto w = run_obscura(whole);
  ASSERT_EQ(w.exit_code, 0) << w.output;
  for (const char* ext : {".csv", ".ply"}) {
    const std::string a = file_bytes(dir + "/resumed" + ext), b = file_bytes(dir + "/whole" + ext);
    ASSERT_GT(a.size(), 1000u);
    EXPECT_TRUE(a == b) << ext << " of the resumed bake differs from the uninterrupted one";
  }
}

TEST_F(BakeCli, InterruptedByCtrlCResumesBitIdentical) { interrupt_and_resume(dir_.string(), SIGINT); }
TEST_F(BakeCli, KilledResumesBitIdentical) { interrupt_and_resume(dir_.string(), SIGKILL); }

// The same command line serves the first run and every restart: --resume without a checkpoint
// yet bakes from the start, and says so.
TEST_F(BakeCli, ResumeWithoutACheckpointStartsFromScratch) {
  const std::string args = "bake builtin:cornell-box --rays 16 -o ";
  const auto r = run_obscura(args + path("a.csv") + " --checkpoint " + path("none.ckpt") + " --resume");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("no checkpoint"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("from scratch"), std::string::npos) << r.output;
  const auto plain = run_obscura(args + path("b.csv"));
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  EXPECT_EQ(file_bytes(path("a.csv")), file_bytes(path("b.csv")));
  EXPECT_FALSE(fs::exists(path("none.ckpt")));
}


// COLOR_0 follows glTF's meaning, 1 = unoccluded: with colour bleeding it is W / Rave per channel
// (clamped to 1), W being the CSV's raw value, and the file says so in its extras.
TEST_F(BakeCli, GlbColoursAreWOverRave) {
  const auto r = run_obscura("bake builtin:cornell-box --rays 64 -o " + path("c.glb") + " -o " + path("c.csv") +
                             " -o " + path("c.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_valid_gltf(path("c.glb"));
  const nlohmann::json summary = nlohmann::json::parse(std::ifstream(path("c.json")));
  const std::vector<float> rave = summary["Rave"].get<std::vector<float>>();
  const Glb glb(path("c.glb"));
  const nlohmann::json& extras = glb.json["extras"]["obscura"];
  EXPECT_EQ(extras["W_open"].get<std::vector<float>>(), rave);
  EXPECT_EQ(extras["color_bleeding"], true);
  EXPECT_NE(extras["W_normalisation"].get<std::string>().find("W / W_open"), std::string::npos);
  std::vector<float> colours;
  for (const auto& mesh : glb.json["meshes"]) {
    const std::vector<float> c = glb.floats(mesh["primitives"][0]["attributes"]["COLOR_0"].get<int>());
    colours.insert(colours.end(), c.begin(), c.end());
  }
  std::string header;
  const auto rows = read_csv(path("c.csv"), &header);
  ASSERT_EQ(colours.size(), 3 * rows.size()) << "one colour per baked vertex, in the same order";
  size_t open = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      const double expected = std::min(1.0, rows[i][6 + c] / rave[c]);
      ASSERT_NEAR(colours[3 * i + c], expected, 1e-6 * expected + 1e-7) << "vertex " << i << " channel " << c;
    }
    open += colours[3 * i] > 0.999f ? 1 : 0;
  }
  EXPECT_GT(open, 0u) << "the box's open front edge must reach 1";
}

// With the default local ambient term every vertex carries the IA its indirect light uses, as the
// application-specific attribute _IA (glTF 2.0 3.7.2.1: names starting with an underscore), equal
// to the CSV's ia_r/g/b; the analytic term has one IA, in the extras, and no _IA.
TEST_F(BakeCli, GlbCarriesTheLocalIa) {
  for (const char* ambient : {"local", "analytic"}) {
    const auto r = run_obscura(std::string("bake builtin:cornell-box --rays 8 --ambient ") + ambient + " -o " +
                               path("l.glb") + " -o " + path("l.csv"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    expect_valid_gltf(path("l.glb"));
    const Glb glb(path("l.glb"));
    std::vector<float> ia;
    for (const auto& mesh : glb.json["meshes"]) {
      const nlohmann::json& attributes = mesh["primitives"][0]["attributes"];
      ASSERT_EQ(attributes.contains("_IA"), std::string(ambient) == "local") << ambient;
      if (!attributes.contains("_IA")) continue;
      const std::vector<float> v = glb.floats(attributes["_IA"].get<int>());
      ia.insert(ia.end(), v.begin(), v.end());
    }
    if (std::string(ambient) != "local") continue;
    EXPECT_NE(glb.json["extras"]["obscura"]["indirect_light"].get<std::string>().find("_IA"), std::string::npos);
    std::string header;
    const auto rows = read_csv(path("l.csv"), &header);
    ASSERT_EQ(header, "x,y,z,nx,ny,nz,r,g,b,ia_r,ia_g,ia_b");
    ASSERT_EQ(ia.size(), 3 * rows.size()) << "one IA per baked vertex, in the same order";
    for (size_t i = 0; i < rows.size(); ++i)
      for (int c = 0; c < 3; ++c)
        ASSERT_NEAR(ia[3 * i + c], rows[i][9 + c], 1e-6 * rows[i][9 + c] + 1e-7) << "vertex " << i << " channel " << c;
  }
}

// An open plane is unoccluded everywhere: COLOR_0 is 1 with and without colour bleeding.
TEST_F(BakeCli, GlbColourOfAnOpenPointIsOne) {
  for (const char* bleeding : {"on", "off"}) {
    const auto r = run_obscura(std::string("bake builtin:open-plane --rays 16 --color-bleeding ") + bleeding + " -o " +
                               path("o.glb"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const Glb glb(path("o.glb"));
    for (const auto& mesh : glb.json["meshes"])
      for (float c : glb.floats(mesh["primitives"][0]["attributes"]["COLOR_0"].get<int>()))
        ASSERT_NEAR(c, 1.0f, 1e-6f) << "colour bleeding " << bleeding;
  }
}

// The base colour textures, their alpha, the alpha mode and cutoff survive the export: the .glb,
// read back with obscura's own importer, has the source's materials texel for texel (up to the
// 8-bit sRGB of a PNG), on every target.
TEST_F(BakeCli, GlbKeepsTexturesAndAlphaAndReadsBack) {
  const obscura::Scene source = *obscura::make_builtin_scene("plant");
  const obscura::Material* leaf = nullptr;
  for (const obscura::Material& m : source.materials) leaf = m.name == "leaf" ? &m : leaf;
  ASSERT_TRUE(leaf && leaf->color_texture && leaf->alpha_texture);
  for (const char* target : {"vertex", "patch --patch-size 0.2", "atlas --resolution 128"}) {
    const auto r = run_obscura(std::string("bake builtin:plant --rays 4 --target ") + target + " -o " + path("p.glb"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    expect_valid_gltf(path("p.glb"));
    const obscura::Scene back = obscura::load_scene(path("p.glb"));
    const obscura::Material* read = nullptr;
    for (const obscura::Material& m : back.materials) read = m.name == "leaf" ? &m : read;
    ASSERT_TRUE(read) << target;
    ASSERT_TRUE(read->color_texture) << target;
    ASSERT_EQ(read->alpha_texture, read->color_texture) << target << ": glTF keeps coverage in the base colour's alpha";
    EXPECT_EQ(read->alpha_mode, obscura::Material::AlphaMode::kMask);
    EXPECT_EQ(read->alpha_cutoff, leaf->alpha_cutoff);
    const obscura::Texture& a = *leaf->color_texture;
    const obscura::Texture& b = *read->color_texture;
    ASSERT_EQ(b.width(), a.width());
    ASSERT_EQ(b.height(), a.height());
    for (size_t i = 0; i < a.texels().size(); ++i) {
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(obscura::to_srgb8(b.texels()[i][c]), obscura::to_srgb8(a.texels()[i][c])) << target << " texel " << i;
      ASSERT_NEAR(b.alpha_values()[i], a.alpha_values()[i], 0.5 / 255 + 1e-6) << target << " texel " << i;
    }
    // The diffuse reflectivity the renderer sees: the base colour factor carries colour x diffuse.
    for (const obscura::Vec2 uv : {obscura::Vec2{0.5f, 0.5f}, obscura::Vec2{0.3f, 0.8f}}) {
      const obscura::Rgb want = leaf->diffuse_reflectivity(uv), got = read->diffuse_reflectivity(uv);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 0.01 * want[c] + 1e-3) << target;
    }
    // The leaves' texture coordinates came along: the cut-out outline is where it was.
    size_t leaves = 0;
    for (const obscura::SceneObject& o : back.objects)
      if (o.name == "leaves") {
        ++leaves;
        EXPECT_FALSE(o.mesh.uvs.empty()) << target;
      }
    EXPECT_EQ(leaves, 1u) << target;
  }
}

// A JSON material with separate colour and alpha textures of different sizes and blended
// coverage: one RGBA image with the alpha resampled, alphaMode BLEND.
TEST_F(BakeCli, GlbJoinsColourAndAlphaTexturesAndKeepsBlend) {
  obscura::Image colour(8, 8);
  colour.add_layer("rgb");
  for (size_t i = 0; i < colour.pixel_count(); ++i)
    colour.layers[0].pixels[i] = obscura::Rgb(float(i % 8) / 8, 0.5f, 0.25f);
  obscura::write_png(path("colour.png"), colour, "rgb");
  std::vector<float> coverage(4 * 4);
  for (size_t i = 0; i < coverage.size(); ++i) coverage[i] = (i % 4) < 2 ? 1.0f : 0.25f;
  const obscura::Texture alpha(4, 4, std::vector<obscura::Rgb>(16, obscura::Rgb(1.0f)), coverage);
  const std::vector<uint8_t> png = obscura::encode_texture_png(alpha, "alpha.png");
  std::ofstream(path("alpha.png"), std::ios::binary).write(reinterpret_cast<const char*>(png.data()), png.size());
  std::ofstream(path("s.json")) << R"({"version": 1,
    "materials": {"veil": {"color": [0.9, 0.9, 0.9], "texture": "colour.png", "alpha": "alpha.png",
                           "alpha_mode": "blend"},
                  "ground": {}},
    "objects": [{"name": "ground", "quad": {"corner": [-1, 0, 1], "edge_u": [2, 0, 0], "edge_v": [0, 0, -2]},
                 "material": "ground"},
                {"name": "veil", "quad": {"corner": [-0.5, 0.3, 0.5], "edge_u": [1, 0, 0], "edge_v": [0, 0, -1]},
                 "material": "veil"}],
    "lights": [{"type": "directional", "direction": [0, -1, 0], "irradiance": [1, 1, 1]}]})";
  const auto r = run_obscura("bake " + path("s.json") + " --rays 8 -o " + path("s.glb"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_valid_gltf(path("s.glb"));
  const obscura::Scene back = obscura::load_scene(path("s.glb"));
  const obscura::Material* veil = nullptr;
  for (const obscura::Material& m : back.materials) veil = m.name == "veil" ? &m : veil;
  ASSERT_TRUE(veil && veil->color_texture);
  EXPECT_EQ(veil->alpha_mode, obscura::Material::AlphaMode::kBlend);
  ASSERT_EQ(veil->alpha_texture, veil->color_texture);
  EXPECT_EQ(veil->color_texture->width(), 8);
  // At the colour texels' centres the joined image holds the alpha texture's coverage there.
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x)
      ASSERT_NEAR(veil->alpha_texture->alpha_values()[size_t(y) * 8 + x],
                  alpha.alpha({(x + 0.5f) / 8, 1 - (y + 0.5f) / 8}), 0.5 / 255 + 1e-6)
          << x << ", " << y;
}

// The PLY has an ao property only when --ao asked for it.
TEST_F(BakeCli, PlyHasAoOnlyWithAo) {
  for (const bool ao : {false, true}) {
    const auto r =
        run_obscura(std::string("bake builtin:cornell-box --rays 8 ") + (ao ? "--ao " : "") + "-o " + path("m.ply"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const std::string bytes = file_bytes(path("m.ply"));
    const std::string header = bytes.substr(0, bytes.find("end_header"));
    EXPECT_EQ(header.find("property float ao") != std::string::npos, ao) << header;
    EXPECT_NE(header.find("property float ia_r"), std::string::npos) << "the default local IA";
    // Every vertex record has the size the header declares: 6 + 3 + (ao) + 3 (IA) floats and 3 bytes.
    const size_t vertices = std::stoul(header.substr(header.find("element vertex ") + 15));
    const size_t faces = std::stoul(header.substr(header.find("element face ") + 13));
    const size_t body = bytes.size() - (bytes.find("end_header\n") + 11);
    EXPECT_EQ(body, vertices * (4 * (ao ? 13 : 12) + 3) + faces * 13);
  }
}

}  // namespace
