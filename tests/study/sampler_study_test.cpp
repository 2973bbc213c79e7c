// The sampler study: deterministic across thread counts, the reference cached and reused, and its
// MSE meaning what it says (random sampling's MSE is the per-ray variance over N).
#include "study/sampler_study.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "accel/embree_device.h"
#include "core/error.h"
#include "image/temp_dir.h"
#include "scene/builtin_scenes.h"

namespace obscura {
namespace {

SamplerStudySettings small_study(uint32_t threads) {
  SamplerStudySettings s;
  s.samplers = {"random", "sobol"};
  s.sample_counts = {4, 16};
  s.runs = 3;
  s.width = 40;
  s.height = 30;
  s.reference_rays = 256;
  s.seed = 5;
  s.threads = threads;
  return s;
}

struct CornellBox : ::testing::Test {
  CornellBox() : scene(*make_builtin_scene("cornell-box")), rs(device, scene) {}
  EmbreeDevice device;
  Scene scene;
  RayScene rs;
  Camera camera = scene.camera ? *scene.camera : Camera{};
  ObscuranceSettings obscurance;
};

TEST_F(CornellBox, SameResultOnAnyThreadCount) {
  test::TempDir one, two;
  const SamplerStudyResult a = run_sampler_study(rs, camera, small_study(1), obscurance, one.path(), nullptr);
  const SamplerStudyResult b = run_sampler_study(rs, camera, small_study(2), obscurance, two.path(), nullptr);
  ASSERT_EQ(a.cells.size(), 4u);
  ASSERT_EQ(b.cells.size(), 4u);
  EXPECT_EQ(a.hit_pixels, b.hit_pixels);
  for (size_t i = 0; i < a.cells.size(); ++i) {
    EXPECT_EQ(a.cells[i].sampler, b.cells[i].sampler);
    EXPECT_EQ(a.cells[i].mse, b.cells[i].mse);
    EXPECT_EQ(a.cells[i].mse_map, b.cells[i].mse_map);
    EXPECT_EQ(a.cells[i].rays, b.cells[i].rays);
  }
  for (size_t i = 0; i < a.reference.size(); ++i) ASSERT_EQ(a.reference[i].g, b.reference[i].g);
}

TEST_F(CornellBox, ReferenceIsCachedAndReused) {
  test::TempDir dir;
  const SamplerStudyResult a = run_sampler_study(rs, camera, small_study(0), obscurance, dir.path(), nullptr);
  EXPECT_FALSE(a.reference_cached);
  EXPECT_TRUE(std::filesystem::exists(a.reference_path));
  const SamplerStudyResult b = run_sampler_study(rs, camera, small_study(0), obscurance, dir.path(), nullptr);
  EXPECT_TRUE(b.reference_cached);
  EXPECT_EQ(a.reference_path, b.reference_path);
  for (size_t i = 0; i < a.cells.size(); ++i) EXPECT_EQ(a.cells[i].mse, b.cells[i].mse);
  // Another setting the reference depends on gives another cache entry.
  ObscuranceSettings step = obscurance;
  step.rho = "step";
  const SamplerStudyResult c = run_sampler_study(rs, camera, small_study(0), step, dir.path(), nullptr);
  EXPECT_FALSE(c.reference_cached);
  EXPECT_NE(c.reference_path, a.reference_path);
}

TEST_F(CornellBox, RandomMseIsRayVarianceOverN) {
  // For independent rays E[(W_N - W)^2] = sigma^2 / N per pixel, and the reference estimates
  // sigma^2; averaged over pixels the two sides agree up to the runs' noise and the reference's
  // own error (its floor). The 6 runs x 1200 pixels give a relative standard error near 3 %.
  SamplerStudySettings s = small_study(0);
  s.samplers = {"random"};
  s.sample_counts = {8};
  s.runs = 6;
  s.reference_rays = 1024;
  test::TempDir dir;
  const SamplerStudyResult r = run_sampler_study(rs, camera, s, obscurance, dir.path(), nullptr);
  double predicted = 0;
  for (float v : r.ray_variance) predicted += v / 8;
  predicted = predicted / r.hit_pixels + r.reference_mse;
  const SamplerStudyCell& c = r.cells.at(0);
  EXPECT_NEAR(c.mse, predicted, 4 * c.mse_stderr + 0.02 * predicted) << "stderr " << c.mse_stderr;
  EXPECT_LT(c.mse_stderr, 0.1 * c.mse) << "the test must be able to fail";
}

TEST(SamplerStudySettings, BadSettingsAreInputErrors) {
  SamplerStudySettings s;
  s.runs = 1;
  EXPECT_THROW(validate(s), InputError);
  s = {};
  s.sample_counts = {4, 0};
  EXPECT_THROW(validate(s), InputError);
  s = {};
  s.samplers = {"nope"};
  EXPECT_THROW(validate(s), InputError);
  s = {};
  s.width = 0;
  EXPECT_THROW(validate(s), InputError);
}

}  // namespace
}  // namespace obscura
