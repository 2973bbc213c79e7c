// Sparse obscurances on the Cornell box: the interpolation error it reports from its validation
// pixels matches its error against the dense image, and it estimates far fewer pixels.
#include "render/sparse_obscurance.h"

#include <gtest/gtest.h>

#include <cmath>

#include "accel/embree_device.h"
#include "core/error.h"
#include "obscurance/ambient.h"
#include "render/render_job.h"
#include "sampling/sampler.h"
#include "scene/builtin_scenes.h"

namespace obscura {
namespace {

struct SparseCornell : ::testing::Test {
  static constexpr uint32_t kW = 160, kH = 120;
  SparseCornell()
      : scene(*make_builtin_scene("cornell-box")),
        rs(device, scene),
        falloff(make_falloff("sqrt")),
        sampler(make_sampler("halton", 64, 9)),
        estimator(rs, *falloff, *sampler, default_dmax(rs.bounds()), true, compute_ambient(scene, true).average_reflectivity),
        hits(primary_hits(rs, *scene.camera, kW, kH)) {}
  EmbreeDevice device;
  Scene scene;
  RayScene rs;
  std::unique_ptr<Falloff> falloff;
  std::unique_ptr<Sampler> sampler;
  ObscuranceEstimator estimator;
  std::vector<PrimaryHit> hits;
};

// The validation pixels are a uniform random sample (without replacement) of the interpolated
// ones, so their mean squared error estimates the mean over all interpolated pixels, with the
// standard error reported. The dense image uses the same element keys, so at every estimated
// pixel sparse and dense agree exactly, and the actual RMSE over the interpolated pixels must lie
// within 4 reported standard errors of the reported RMSE (two-sided false alarm 6e-5).
TEST_F(SparseCornell, StaysWithinItsReportedError) {
  SparseSettings s;
  s.validation = 400;
  const SparseGridResult r = sparse_obscurance(hits, kW, kH, estimator, Dim::Obscurance, s, 0, 0, nullptr);
  ASSERT_EQ(r.stats.validation, 400u);
  double sum = 0;
  uint64_t n = 0, hit_pixels = 0;
  for (size_t i = 0; i < hits.size(); ++i) {
    if (!hits[i].valid) continue;
    ++hit_pixels;
    const ObscuranceEstimate dense = estimator.estimate(hits[i].p, hits[i].ng, hits[i].ns, i, Dim::Obscurance);
    if (r.kind[i] == kSparseInterpolated) {
      const Rgb d = r.w[i] - dense.w;
      sum += (double(d.r) * d.r + double(d.g) * d.g + double(d.b) * d.b) / 3, ++n;
    } else {
      ASSERT_EQ(r.w[i].g, dense.w.g) << "estimated pixel " << i << " differs from the dense image";
    }
  }
  const double actual = std::sqrt(sum / n);
  std::printf("estimated %llu of %llu hit pixels (+%u validation), interpolated %llu; RMSE reported %.4f +- %.4f, "
              "actual %.4f\n",
              static_cast<unsigned long long>(r.stats.estimated), static_cast<unsigned long long>(hit_pixels), r.stats.validation,
              static_cast<unsigned long long>(r.stats.interpolated), r.stats.rmse, r.stats.rmse_stderr, actual);
  EXPECT_EQ(n, r.stats.interpolated);
  EXPECT_NEAR(actual, r.stats.rmse, 4 * r.stats.rmse_stderr);
  EXPECT_LT(r.stats.rmse_stderr, 0.2 * r.stats.rmse) << "the test must be able to fail";
  EXPECT_LT(r.stats.estimated + r.stats.validation, hit_pixels / 2) << "sparse should estimate well under half the pixels";
}

TEST_F(SparseCornell, DeterministicOnAnyThreadCount) {
  const SparseSettings s;
  const SparseGridResult a = sparse_obscurance(hits, kW, kH, estimator, Dim::Obscurance, s, 0, 1, nullptr);
  const SparseGridResult b = sparse_obscurance(hits, kW, kH, estimator, Dim::Obscurance, s, 0, 2, nullptr);
  EXPECT_EQ(a.kind, b.kind);
  for (size_t i = 0; i < a.w.size(); ++i) ASSERT_EQ(a.w[i].r, b.w[i].r);
  EXPECT_EQ(a.stats.rmse, b.stats.rmse);
}

TEST_F(SparseCornell, TighterTolerancesEstimateMorePixels) {
  SparseSettings loose, tight;
  tight.value_tolerance = 0.02f;
  tight.normal_tolerance = 0.005f;
  const SparseGridResult a = sparse_obscurance(hits, kW, kH, estimator, Dim::Obscurance, loose, 0, 0, nullptr);
  const SparseGridResult b = sparse_obscurance(hits, kW, kH, estimator, Dim::Obscurance, tight, 0, 0, nullptr);
  EXPECT_GT(b.stats.estimated, a.stats.estimated);
  SparseSettings bad;
  bad.spacing = 6;
  EXPECT_THROW(sparse_obscurance(hits, kW, kH, estimator, Dim::Obscurance, bad, 0, 0, nullptr), InputError);
}

}  // namespace
}  // namespace obscura
