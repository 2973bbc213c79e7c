// Image regression with a statistical meaning (STYLE.md point 13). Each case's reference is the
// per-pixel mean and variance of kReferenceSeeds renders with independent seeds, stored in
// tests/data/regression/<case>.exr (layers "<aov>-mean", "<aov>-variance") with the settings in
// <case>.json. The test renders kTestSeeds other seeds and compares them pixel by pixel
// (support/image_statistics.h):
// - a pixel is flagged when some channel's two-sample t exceeds the critical value of a per-pixel
//   false-alarm rate kPixelAlpha (Bonferroni over R, G, B);
// - an image fails when more pixels are flagged than Binomial(pixels, kPixelAlpha) exceeds with
//   probability kImageTail, or when a channel's image mean moved by more than kMeanShiftSigmas
//   standard errors (a small shift everywhere, e.g. 2 % more indirect light), or when a pixel
//   that is the same under every seed changed.
// So each tested layer raises a false alarm with probability about kImageTail + 3 x 5.7e-7, and
// the whole suite (9 layers) with about 2e-5. On failure a PNG report (reference mean, fresh
// mean, |t| map with flagged pixels in red) is written and its path printed.
//
// A change that is meant to change the pictures regenerates the references:
//   OBSCURA_REGENERATE_REFERENCES=1 build/release/tests/render_tests --gtest_filter='ImageRegression*'
// (then look at the new images and say why in the commit).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "image/image_io.h"
#include "render/render_job.h"
#include "scene/scene_loader.h"
#include "support/image_statistics.h"

namespace obscura {
namespace {

constexpr uint32_t kReferenceSeeds = 48;   // seeds 1000 .. 1047
constexpr uint32_t kTestSeeds = 8;         // seeds 1 .. 8
constexpr uint64_t kReferenceFirstSeed = 1000, kTestFirstSeed = 1;
constexpr double kPixelAlpha = 1e-3;
constexpr double kImageTail = 1e-6;
constexpr double kMeanShiftSigmas = 5.0;  // two-sided 5.7e-7 per channel
constexpr int kFormatVersion = 1;

struct RegressionCase {
  std::string name, scene, integrator;
  uint32_t width, height, spp;
  std::vector<std::string> layers;
  ObscuranceSettings obscurance;
};

ObscuranceSettings no_color_bleeding_exp() {
  ObscuranceSettings s;
  s.color_bleeding = false;
  s.rho = "exp";
  return s;
}

std::vector<RegressionCase> cases() {
  return {
      {"cornell-obscurance", "builtin:cornell-box", "obscurance", 48, 36, 8, {"final", "obscurance"}, {}},
      {"cornell-obscurance-grey-exp", "builtin:cornell-box", "obscurance", 48, 36, 8, {"obscurance"},
       no_color_bleeding_exp()},
      // 64 spp: at 16 the path tracer's pixel means are skewed enough to flag 2e-3 of the pixels
      // instead of 1e-3 (DISABLED_Calibration below).
      {"cornell-pathtrace", "builtin:cornell-box", "pathtrace", 48, 36, 64, {"final"}, {}},
      {"cornell-ao", "builtin:cornell-box", "ao", 48, 36, 8, {"final"}, {}},
      {"kitchen-vase-mixed", "builtin:kitchen-vase-mixed", "obscurance", 48, 36, 8, {"final", "obscurance"}, {}},
      {"plant", "builtin:plant", "obscurance", 48, 36, 8, {"final", "obscurance"}, {}},
  };
}

std::string data_dir() { return std::string(OBSCURA_TEST_DATA) + "/regression"; }

RenderSettings render_settings(const RegressionCase& c, uint64_t seed) {
  RenderSettings r;
  r.integrator = c.integrator;
  r.width = c.width;
  r.height = c.height;
  r.spp = c.spp;
  r.seed = seed;
  return r;
}

// What the reference was made from: a reference is only valid for exactly these settings.
nlohmann::json description(const RegressionCase& c) {
  nlohmann::json render = to_json(render_settings(c, 0));
  render.erase("seed");
  render.erase("threads");
  return {{"version", kFormatVersion},
          {"scene", c.scene},
          {"layers", c.layers},
          {"render", render},
          {"obscurance", to_json(c.obscurance)},
          {"reference_first_seed", kReferenceFirstSeed},
          {"reference_seeds", kReferenceSeeds}};
}

// Per layer: the stack of images of `count` seeds from `first`.
std::vector<std::vector<std::vector<Rgb>>> render_stack(const RegressionCase& c, uint64_t first, uint32_t count) {
  const Scene scene = load_scene(c.scene);
  EmbreeDevice device;
  const RayScene rs(device, scene);
  std::vector<std::vector<std::vector<Rgb>>> stacks(c.layers.size());
  for (uint32_t k = 0; k < count; ++k) {
    const RenderResult result = render_image(rs, *scene.camera, render_settings(c, first + k), c.obscurance, nullptr);
    for (size_t l = 0; l < c.layers.size(); ++l) {
      const ImageLayer* layer = result.image.find(c.layers[l]);
      if (!layer) throw std::runtime_error("no layer " + c.layers[l]);
      stacks[l].push_back(layer->pixels);
    }
  }
  return stacks;
}

void regenerate(const RegressionCase& c) {
  const auto stacks = render_stack(c, kReferenceFirstSeed, kReferenceSeeds);
  Image image(int(c.width), int(c.height));
  for (size_t l = 0; l < c.layers.size(); ++l) {
    const test::PixelMoments m = test::pixel_moments(stacks[l]);
    image.add_layer(c.layers[l] + "-mean").pixels = m.mean;
    image.add_layer(c.layers[l] + "-variance").pixels = m.variance;
  }
  std::filesystem::create_directories(data_dir());
  write_exr(data_dir() + "/" + c.name + ".exr", image);
  std::ofstream(data_dir() + "/" + c.name + ".json") << description(c).dump(2) << "\n";
}

// Reference mean | fresh mean | |t| (grey up to twice the critical value, red where flagged),
// each pixel drawn 4 x 4 so the small images can be looked at.
std::string write_report(const RegressionCase& c, const std::string& layer, const test::PixelMoments& reference,
                         const test::PixelMoments& fresh, const test::RegressionVerdict& v) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "obscura-image-regression";
  std::filesystem::create_directories(dir);
  constexpr int kZoom = 4;
  const int w = int(c.width), h = int(c.height);
  Image report(3 * w * kZoom, h * kZoom);
  ImageLayer& out = report.add_layer("report");
  for (int y = 0; y < h * kZoom; ++y) {
    for (int x = 0; x < 3 * w * kZoom; ++x) {
      const int panel = x / (w * kZoom);
      const size_t i = size_t(y / kZoom) * w + (x % (w * kZoom)) / kZoom;
      const float t = v.t_max[i];
      out.pixels[size_t(y) * 3 * w * kZoom + x] =
          panel == 0   ? reference.mean[i]
          : panel == 1 ? fresh.mean[i]
          : t > v.t_critical ? Rgb(1.0f, 0.0f, 0.0f)
                             : Rgb(std::min(1.0f, t / float(2 * v.t_critical)));
    }
  }
  const std::string path = (dir / (c.name + "-" + layer + ".png")).string();
  write_png(path, report, "report");
  return path;
}

// gtest prints the case by name, not as bytes.
void PrintTo(const RegressionCase& c, std::ostream* os) { *os << c.name; }

class ImageRegression : public ::testing::TestWithParam<RegressionCase> {};

TEST_P(ImageRegression, MatchesTheStoredReference) {
  const RegressionCase& c = GetParam();
  if (const char* regen = std::getenv("OBSCURA_REGENERATE_REFERENCES"); regen && std::string(regen) == "1") {
    regenerate(c);
    GTEST_SKIP() << "regenerated " << data_dir() << "/" << c.name << ".exr";
  }
  const std::string exr = data_dir() + "/" + c.name + ".exr", json = data_dir() + "/" + c.name + ".json";
  ASSERT_TRUE(std::filesystem::exists(exr) && std::filesystem::exists(json))
      << "no reference for " << c.name << "; make it with OBSCURA_REGENERATE_REFERENCES=1";
  const nlohmann::json stored = nlohmann::json::parse(std::ifstream(json));
  ASSERT_EQ(stored, description(c)) << c.name << ": the reference was made with other settings; regenerate it "
                                    << "with OBSCURA_REGENERATE_REFERENCES=1";
  const Image reference_image = read_exr(exr);
  const auto stacks = render_stack(c, kTestFirstSeed, kTestSeeds);
  for (size_t l = 0; l < c.layers.size(); ++l) {
    const ImageLayer* mean = reference_image.find(c.layers[l] + "-mean");
    const ImageLayer* variance = reference_image.find(c.layers[l] + "-variance");
    ASSERT_TRUE(mean && variance) << exr << " lacks layer " << c.layers[l];
    test::PixelMoments reference;
    reference.mean = mean->pixels;
    reference.variance = variance->pixels;
    reference.samples = kReferenceSeeds;
    const test::PixelMoments fresh = test::pixel_moments(stacks[l]);
    const test::RegressionVerdict v = test::compare_moments(reference, fresh, kPixelAlpha, kImageTail, kMeanShiftSigmas);
    if (!v.passed()) {
      ADD_FAILURE() << c.name << " layer " << c.layers[l] << ": " << v.flagged << " of " << v.pixels_tested
                    << " pixels flagged (|t| > " << v.t_critical << ", at most " << v.flagged_allowed
                    << " allowed), " << v.deterministic_mismatch << " constant pixels changed, mean shift "
                    << v.mean_shift_z[0] << ", " << v.mean_shift_z[1] << ", " << v.mean_shift_z[2]
                    << " sigma (limit " << v.mean_shift_limit << "); report: "
                    << write_report(c, c.layers[l], reference, fresh, v);
    }
    // A test that passes because nothing varies would mean nothing.
    EXPECT_GT(v.pixels_tested, c.width * c.height / 4) << c.name << " layer " << c.layers[l];
  }
}

// Checks the stated false-alarm rates against the renderer itself: 40 disjoint groups of fresh
// seeds against each reference; prints the flagged pixels per group (expected about
// kPixelAlpha x pixels) and the mean-shift z (expected N(0, 1)). Slow, so not run by default:
//   build/release/tests/render_tests --gtest_also_run_disabled_tests --gtest_filter='*DISABLED_Calibration*'
TEST_P(ImageRegression, DISABLED_Calibration) {
  const RegressionCase& c = GetParam();
  const Image reference_image = read_exr(data_dir() + "/" + c.name + ".exr");
  constexpr uint32_t kGroups = 40;
  const auto stacks = render_stack(c, 100000, kGroups * kTestSeeds);
  for (size_t l = 0; l < c.layers.size(); ++l) {
    test::PixelMoments reference;
    reference.mean = reference_image.find(c.layers[l] + "-mean")->pixels;
    reference.variance = reference_image.find(c.layers[l] + "-variance")->pixels;
    reference.samples = kReferenceSeeds;
    size_t flagged = 0, tested = 0, failed = 0;
    double z2 = 0;
    for (uint32_t g = 0; g < kGroups; ++g) {
      const std::vector<std::vector<Rgb>> group(stacks[l].begin() + g * kTestSeeds,
                                                stacks[l].begin() + (g + 1) * kTestSeeds);
      const test::RegressionVerdict v =
          test::compare_moments(reference, test::pixel_moments(group), kPixelAlpha, kImageTail, kMeanShiftSigmas);
      flagged += v.flagged;
      tested += v.pixels_tested;
      failed += v.passed() ? 0 : 1;
      for (double z : v.mean_shift_z) z2 += z * z;
    }
    std::printf("%s %s: flagged rate %.2e (alpha %.0e), mean-shift z rms %.2f (expect 1), %zu of %u groups fail\n",
                c.name.c_str(), c.layers[l].c_str(), double(flagged) / tested, kPixelAlpha,
                std::sqrt(z2 / (3 * kGroups)), failed, kGroups);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, ImageRegression, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<RegressionCase>& info) {
                           std::string name = info.param.name;
                           for (char& ch : name)
                             if (ch == '-') ch = '_';
                           return name;
                         });

}  // namespace
}  // namespace obscura

namespace obscura::test {
namespace {

TEST(ImageStatistics, StudentTMatchesTables) {
  // Two-sided critical values from published t tables.
  EXPECT_NEAR(student_t_critical(0.05, 10), 2.228, 1e-3);
  EXPECT_NEAR(student_t_critical(0.01, 30), 2.750, 1e-3);
  EXPECT_NEAR(student_t_critical(0.001, 5), 6.869, 1e-3);
  EXPECT_NEAR(student_t_two_sided_p(1.96, 1e6), 0.05, 1e-4);  // the normal limit
  EXPECT_NEAR(student_t_two_sided_p(1.0, 1), 0.5, 1e-12);      // Cauchy: atan
}

TEST(ImageStatistics, BinomialBoundHoldsItsTail) {
  // Binomial(1000, 0.01): P(K > 20) = 1.1e-3, P(K > 21) = 4.8e-4.
  EXPECT_EQ(binomial_upper_bound(1000, 0.01, 1e-3), 21u);
  EXPECT_EQ(binomial_upper_bound(100, 0.0, 1e-6), 0u);
}

TEST(ImageStatistics, FlagsAShiftAndPassesTheSameDistribution) {
  // Synthetic stacks: 2,000 pixels of N(0.5, 0.1^2) per seed.
  std::mt19937_64 rng(5);
  std::normal_distribution<float> noise(0.5f, 0.1f);
  const auto stack = [&](uint32_t seeds, float scale) {
    std::vector<std::vector<Rgb>> s(seeds, std::vector<Rgb>(2000));
    for (auto& image : s)
      for (Rgb& p : image) p = Rgb(noise(rng) * scale);
    return s;
  };
  const PixelMoments reference = pixel_moments(stack(48, 1.0f));
  const RegressionVerdict same = compare_moments(reference, pixel_moments(stack(8, 1.0f)), 1e-3, 1e-6, 5.0);
  EXPECT_TRUE(same.passed()) << same.flagged << " flagged, shift " << same.mean_shift_z[0];
  // 2 % brighter: 0.01 against a pixel mean's error of 0.1 / sqrt(8) = 0.035 is invisible per
  // pixel, but over 2,000 pixels it is a ~12 sigma mean shift.
  const RegressionVerdict brighter = compare_moments(reference, pixel_moments(stack(8, 1.02f)), 1e-3, 1e-6, 5.0);
  EXPECT_FALSE(brighter.passed());
  EXPECT_GT(brighter.mean_shift_z[0], 5.0);
}

}  // namespace
}  // namespace obscura::test
