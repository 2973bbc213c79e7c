// Sparse lightmap bakes (bake/sparse_atlas_bake.h): the sparse atlas bake of the Cornell box stays
// within the error it reports against the dense bake, on any thread count, with far fewer rays.
#include "bake/sparse_atlas_bake.h"

#include <gtest/gtest.h>

#include <cmath>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "bake/bake_elements.h"
#include "bake/bake_job.h"
#include "bake/baker.h"
#include "core/error.h"
#include "scene/builtin_scenes.h"

namespace obscura {
namespace {

// The Cornell box's lightmap, dense and sparse with the same seed. Estimated texels use the same
// element index and rays as the dense bake, so they match it (up to stream arithmetic); the
// validation texels are a uniform random sample of the interpolated ones, so the actual RMSE over
// the interpolated texels must lie within 4 reported standard errors of the reported RMSE
// (two-sided false alarm 6e-5).
struct SparseAtlasBake : ::testing::Test {
  SparseAtlasBake() : scene(*make_builtin_scene("cornell-box")), rs(device, scene) {
    settings.target = BakeTarget::Atlas;
    settings.atlas.resolution = 160;
    settings.rays = 64;
    Warnings warnings;
    elements = make_bake_elements(scene, settings, warnings);
  }
  SparseBakeResult sparse(uint32_t threads, BakeValues& values) const {
    const Baker baker(rs, elements, settings, obscurance, RenderSettings{});
    return run_sparse_atlas_bake(baker, elements, SparseSettings{}, 0, threads, values, nullptr);
  }
  EmbreeDevice device;
  Scene scene;
  RayScene rs;
  BakeSettings settings;
  ObscuranceSettings obscurance;
  BakeElements elements;
};

TEST_F(SparseAtlasBake, StaysWithinItsReportedError) {
  BakeValues dense, values;
  const Baker baker(rs, elements, settings, obscurance, RenderSettings{});
  const BakeRunStats dense_stats = run_bake(baker, dense, BakeJobOptions{}, nullptr);
  const SparseBakeResult r = sparse(2, values);
  ASSERT_EQ(r.kind.size(), elements.elements.size());
  double sum = 0;
  uint64_t n = 0;
  for (size_t i = 0; i < elements.elements.size(); ++i) {
    ASSERT_EQ(values.valid[i], dense.valid[i]) << "texel " << i;
    ASSERT_LT(elements.atlas.triangle_chart[elements.texels[i].object][elements.texels[i].triangle],
              elements.atlas.chart_count);
    if (r.kind[i] == kSparseInterpolated) {
      const Rgb d = values.obscurance[i] - dense.obscurance[i];
      sum += (double(d.r) * d.r + double(d.g) * d.g + double(d.b) * d.b) / 3, ++n;
    } else if (r.kind[i] != kSparseNone) {
      // Equal up to Embree's stream arithmetic (estimate_many groups texels differently here).
      ASSERT_NEAR(values.obscurance[i].g, dense.obscurance[i].g, 1e-6) << "estimated texel " << i
                                                                       << " differs from the dense bake";
    }
  }
  const double actual = std::sqrt(sum / n);
  std::printf("atlas %dx%d, %u charts: estimated %llu of %llu valid texels (+%u validation), interpolated %llu; rays "
              "%llu against %llu dense; RMSE reported %.4f +- %.4f, actual %.4f\n",
              elements.atlas.width, elements.atlas.height, elements.atlas.chart_count,
              static_cast<unsigned long long>(r.sparse.estimated), static_cast<unsigned long long>(r.sparse.points),
              r.sparse.validation, static_cast<unsigned long long>(r.sparse.interpolated),
              static_cast<unsigned long long>(r.run.rays), static_cast<unsigned long long>(dense_stats.rays), r.sparse.rmse,
              r.sparse.rmse_stderr, actual);
  EXPECT_EQ(n, r.sparse.interpolated);
  EXPECT_NEAR(actual, r.sparse.rmse, 4 * r.sparse.rmse_stderr);
  EXPECT_LT(r.sparse.rmse_stderr, 0.2 * r.sparse.rmse) << "the test must be able to fail";
  EXPECT_LT(r.run.rays, dense_stats.rays / 2) << "sparse should cast well under half the rays";
}

TEST_F(SparseAtlasBake, SameResultOnOneAndTwoThreads) {
  BakeValues a, b;
  const SparseBakeResult ra = sparse(1, a), rb = sparse(2, b);
  EXPECT_EQ(ra.kind, rb.kind);
  for (size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a.obscurance[i].r, b.obscurance[i].r) << "texel " << i;
  EXPECT_EQ(a.rays, b.rays);
  EXPECT_EQ(ra.sparse.rmse, rb.sparse.rmse);
}

TEST_F(SparseAtlasBake, OnlyTheAtlasTargetWithoutAdaptiveOrAo) {
  BakeSettings s = settings;
  s.sparse = SparseSettings{};
  EXPECT_NO_THROW(validate(s));
  s.target = BakeTarget::Vertex;
  try {
    validate(s);
    FAIL() << "a sparse vertex bake was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--target atlas"), std::string::npos) << e.what();
  }
  s.target = BakeTarget::Atlas;
  s.ao = true;
  EXPECT_THROW(validate(s), InputError);
  s.ao = false;
  s.target_error = 0.05f;
  EXPECT_THROW(validate(s), InputError);
}

}  // namespace
}  // namespace obscura
