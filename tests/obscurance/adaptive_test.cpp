// Adaptive obscurance sampling against fixed sampling on the Cornell box, at the primary hits of
// a small image (one camera ray per pixel centre), against a 4096-ray stratified reference.
#include "obscurance/adaptive_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "obscurance/ambient.h"
#include "render/pinhole_camera.h"
#include "render/render_job.h"
#include "sampling/hash.h"
#include "scene/builtin_scenes.h"

namespace obscura {
namespace {

struct Point {
  Vec3 p, ng, ns;
};

class AdaptiveCornell : public ::testing::Test {
 protected:
  static constexpr uint32_t kWidth = 48, kHeight = 36;
  AdaptiveCornell() : scene_(*make_builtin_scene("cornell-box")), rs_(device_, scene_), falloff_(make_falloff("sqrt")) {
    dmax_ = default_dmax(rs_.bounds());
    rave_ = compute_ambient(scene_, true).average_reflectivity;
    const PinholeCamera cam(*scene_.camera, kWidth, kHeight);
    for (uint32_t y = 0; y < kHeight; ++y)
      for (uint32_t x = 0; x < kWidth; ++x) {
        const Ray ray = cam.generate(x + 0.5f, y + 0.5f);
        Hit hit;
        if (!rs_.intersect(ray, &hit)) continue;
        const SurfacePoint sp = rs_.surface(ray, hit);
        points_.push_back({sp.position, sp.geometric_normal, sp.shading_normal});
      }
    const auto s = make_sampler("stratified", 4096, 12345);
    const ObscuranceEstimator ref(rs_, *falloff_, *s, dmax_, true, rave_);
    for (size_t i = 0; i < points_.size(); ++i) {
      const ObscuranceEstimate e = ref.estimate(points_[i].p, points_[i].ng, points_[i].ns, i, Dim::Obscurance);
      reference_.push_back(e.w);
      reference_floor_ += (e.variance.r + e.variance.g + e.variance.b) / 3 / 4096 / points_.size();
    }
  }

  static double sq(Rgb a, Rgb b) {
    return ((a.r - b.r) * (a.r - b.r) + (a.g - b.g) * (a.g - b.g) + (a.b - b.b) * (a.b - b.b)) / 3.0;
  }

  EmbreeDevice device_;
  Scene scene_;
  RayScene rs_;
  std::unique_ptr<Falloff> falloff_;
  float dmax_;
  Rgb rave_;
  std::vector<Point> points_;
  std::vector<Rgb> reference_;
  double reference_floor_ = 0;
};

struct Run {
  double mse, rays;  // mean over points
};

TEST_F(AdaptiveCornell, DeterministicAndWithinItsCap) {
  const auto s = make_sampler("random", 8, 3);
  const ObscuranceEstimator batch(rs_, *falloff_, *s, dmax_, true, rave_);
  const AdaptiveObscuranceEstimator adaptive(batch);
  for (size_t i = 0; i < points_.size(); i += 17) {
    const ObscuranceEstimate a = adaptive.estimate(points_[i].p, points_[i].ng, points_[i].ns, i, 3, 0.01f, 100);
    const ObscuranceEstimate b = adaptive.estimate(points_[i].p, points_[i].ng, points_[i].ns, i, 3, 0.01f, 100);
    EXPECT_EQ(a.w.g, b.w.g);
    EXPECT_EQ(a.rays, b.rays);
    EXPECT_LE(a.rays, 96u);  // whole batches only, never past the cap
    EXPECT_GE(a.rays, 16u);  // at least two batches
    EXPECT_EQ(a.rays % 8, 0u);
    const Rgb se = a.standard_error();
    if (a.rays < 96) EXPECT_LT(std::max({se.r, se.g, se.b}), 0.01f);
    // The first batch is the fixed estimate itself; a huge target stops after kMinBatches.
    const ObscuranceEstimate one = adaptive.estimate(points_[i].p, points_[i].ng, points_[i].ns, i, 3, 10.0f, 8);
    const ObscuranceEstimate fixed = batch.estimate(points_[i].p, points_[i].ng, points_[i].ns, i, 3);
    EXPECT_EQ(one.w.r, fixed.w.r);
    EXPECT_EQ(one.rays, 8u);
  }
}

// Adaptive (random batches of 8, target standard error E) against fixed random sampling with the
// same mean number of rays per point. Each run uses its own seed; the per-run MSEs are i.i.d., so
// the difference of the means has a standard error from their spread. Both MSEs include the same
// reference floor (an upper bound of it is printed) which does not change the comparison.
// Fixed random sampling's MSE is exactly sigma^2 / N, so beating it at equal rays is the same as
// reaching its MSE with fewer: the rays fixed sampling would need are printed too.
// Measured (16 runs): adaptive 2.19e-4 at 59 rays/point, fixed 2.39e-4 at 60, about 5 standard errors
// apart; fixed sampling needs about 66 rays for the adaptive MSE.
TEST_F(AdaptiveCornell, SameMseAsFixedSamplingWithFewerRays) {
  const float target = 0.02f;
  const uint32_t batch = 8, max_rays = 2048, runs = 16;
  std::vector<double> mse_a, mse_f, rays_a;
  for (uint32_t run = 0; run < runs; ++run) {
    const auto s = make_sampler("random", batch, hash_combine(100, run));
    const ObscuranceEstimator est(rs_, *falloff_, *s, dmax_, true, rave_);
    const AdaptiveObscuranceEstimator adaptive(est);
    double e2 = 0, rays = 0;
    for (size_t i = 0; i < points_.size(); ++i) {
      const ObscuranceEstimate a = adaptive.estimate(points_[i].p, points_[i].ng, points_[i].ns, i, 3, target, max_rays);
      e2 += sq(a.w, reference_[i]);
      rays += a.rays;
    }
    mse_a.push_back(e2 / points_.size());
    rays_a.push_back(rays / points_.size());
  }
  const double mean_rays = std::accumulate(rays_a.begin(), rays_a.end(), 0.0) / runs;
  const uint32_t fixed_rays = static_cast<uint32_t>(std::ceil(mean_rays));
  for (uint32_t run = 0; run < runs; ++run) {
    const auto s = make_sampler("random", fixed_rays, hash_combine(200, run));
    const ObscuranceEstimator est(rs_, *falloff_, *s, dmax_, true, rave_);
    double e2 = 0;
    for (size_t i = 0; i < points_.size(); ++i)
      e2 += sq(est.estimate(points_[i].p, points_[i].ng, points_[i].ns, i, 3).w, reference_[i]);
    mse_f.push_back(e2 / points_.size());
  }
  auto mean_se = [&](const std::vector<double>& v) {
    const double m = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
    double var = 0;
    for (double x : v) var += (x - m) * (x - m);
    return std::pair{m, std::sqrt(var / (v.size() - 1) / v.size())};
  };
  const auto [ma, sa] = mean_se(mse_a);
  const auto [mf, sf] = mean_se(mse_f);
  std::printf("adaptive: MSE %.3e +- %.1e with %.1f rays/point; fixed %u rays: MSE %.3e +- %.1e (it would need "
              "%.1f rays for the adaptive MSE); floor %.1e\n",
              ma, sa, mean_rays, fixed_rays, mf, sf, fixed_rays * mf / ma, reference_floor_);
  EXPECT_LT(ma + 4 * std::hypot(sa, sf), mf) << "adaptive is not better than fixed at equal rays";
}

}  // namespace
}  // namespace obscura
