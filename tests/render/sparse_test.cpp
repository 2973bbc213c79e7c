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

namespace obscura {
namespace {

// `render --sparse` against the dense render of the same seed. Samples that do not take the cached
// W estimate exactly as the dense render does, and an estimated pixel's cached W is the mean of the
// dense render's own estimates at the samples that take it, so its obscurance AOV equals the dense
// one; an interpolated pixel's error is what the validation pixels (a uniform random sample of the
// interpolated ones) measure. The actual RMSE over the interpolated pixels must lie within 4
// reported standard errors of the reported RMSE (two-sided false alarm 6e-5 under the normal
// approximation of the validation mean).
struct SparseRender : ::testing::Test {
  // The default 8 spp and 5 obscurance rays per hit.
  static constexpr uint32_t kW = 200, kH = 150;
  SparseRender() : scene(*make_builtin_scene("cornell-box")), rs(device, scene) {
    render.width = kW;
    render.height = kH;
  }
  RenderResult run(bool sparse, uint32_t threads) const {
    RenderSettings r = render;
    r.threads = threads;
    ObscuranceSettings o = obscurance;
    if (sparse) o.sparse = SparseSettings{};
    return render_image(rs, *scene.camera, r, o, nullptr);
  }
  EmbreeDevice device;
  Scene scene;
  RayScene rs;
  RenderSettings render;
  ObscuranceSettings obscurance;
};

double channel_mse(Rgb a, Rgb b) {
  const Rgb d = a - b;
  return (double(d.r) * d.r + double(d.g) * d.g + double(d.b) * d.b) / 3;
}

TEST_F(SparseRender, StaysWithinItsReportedError) {
  const RenderResult dense = run(false, 2), sparse = run(true, 2);
  ASSERT_TRUE(sparse.sparse);
  const SparseStats& st = *sparse.sparse;
  const ImageLayer* obs_dense = dense.image.find("obscurance");
  const ImageLayer* obs_sparse = sparse.image.find("obscurance");
  const ImageLayer* kind = sparse.image.find("sparse");
  ASSERT_TRUE(obs_dense && obs_sparse && kind);
  EXPECT_EQ(dense.image.find("sparse"), nullptr);
  double sum = 0;
  uint64_t n = 0;
  for (size_t i = 0; i < kind->pixels.size(); ++i) {
    const double e2 = channel_mse(obs_sparse->pixels[i], obs_dense->pixels[i]);
    if (kind->pixels[i].r == float(kSparseInterpolated)) {
      sum += e2, ++n;
    } else {
      ASSERT_LT(std::sqrt(e2), 1e-5) << "pixel " << i << " (kind " << kind->pixels[i].r << ") differs from the dense render";
    }
  }
  const double actual = std::sqrt(sum / n);
  std::printf("render: estimated %llu of %llu hit pixels (+%u validation), interpolated %llu; obscurance rays %llu "
              "against %llu dense; RMSE reported %.4f +- %.4f, actual %.4f\n",
              static_cast<unsigned long long>(st.estimated), static_cast<unsigned long long>(st.points), st.validation,
              static_cast<unsigned long long>(st.interpolated), static_cast<unsigned long long>(sparse.rays.obscurance),
              static_cast<unsigned long long>(dense.rays.obscurance), st.rmse, st.rmse_stderr, actual);
  EXPECT_EQ(n, st.interpolated);
  EXPECT_NEAR(actual, st.rmse, 4 * st.rmse_stderr);
  EXPECT_LT(st.rmse_stderr, 0.2 * st.rmse) << "the test must be able to fail";
  EXPECT_LT(sparse.rays.obscurance, dense.rays.obscurance / 2) << "sparse should cast well under half the rays";
  EXPECT_GT(sparse.rays.sparse_lookups, 0u);
}

TEST_F(SparseRender, SameImageOnOneAndTwoThreads) {
  const RenderResult a = run(true, 1), b = run(true, 2);
  ASSERT_EQ(a.image.layers.size(), b.image.layers.size());
  for (size_t l = 0; l < a.image.layers.size(); ++l)
    for (size_t i = 0; i < a.image.layers[l].pixels.size(); ++i)
      ASSERT_EQ(a.image.layers[l].pixels[i].g, b.image.layers[l].pixels[i].g) << a.image.layers[l].name << " " << i;
  EXPECT_EQ(a.sparse->rmse, b.sparse->rmse);
  EXPECT_EQ(a.rays.obscurance, b.rays.obscurance);
}

TEST_F(SparseRender, OnlyForTheObscuranceIntegratorWithoutAdaptive) {
  RenderSettings r = render;
  r.integrator = "ao";
  ObscuranceSettings o = obscurance;
  o.sparse = SparseSettings{};
  EXPECT_THROW(render_image(rs, *scene.camera, r, o, nullptr), InputError);
  o.target_error = 0.05f;
  EXPECT_THROW(render_image(rs, *scene.camera, render, o, nullptr), InputError);
}

}  // namespace
}  // namespace obscura
