// The obscurance estimator against closed forms: a point under an infinite parallel plane, a
// point on the inside of a sphere, and an open plane. Each closed form is compared with the mean
// of 32 estimates by different elements, which are independent randomisations of every sampler
// (support/replicas.h): their spread is the estimator's real error, 10-1000x below the
// sample-variance standard error for the structured samplers. Tolerances are Student t quantiles
// of it at a false-alarm rate of 1e-5 per comparison, plus, for the sphere, a bound on the
// tessellation error derived below.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "core/error.h"
#include "obscurance/estimator.h"
#include "sampling/sampler.h"
#include "support/analytic_scenes.h"
#include "support/closed_forms.h"
#include "support/replicas.h"

namespace obscura {
namespace {

constexpr int kReplicas = 32;

using testing::plane_hit_integral;

// W at (p, n) by kReplicas elements: per channel, kReplicas independent estimates.
std::array<std::vector<double>, 3> replicate(const ObscuranceEstimator& est, Vec3 p, Vec3 n) {
  std::array<std::vector<double>, 3> w;
  for (int k = 0; k < kReplicas; ++k) {
    const ObscuranceEstimate e = est.estimate(p, n, n, 1000 + k, Dim::Obscurance);
    for (int ch = 0; ch < 3; ++ch) w[ch].push_back(e.w[ch]);
  }
  return w;
}

struct Case {
  std::string sampler, rho;
  bool color_bleeding;
};

class PlaneClosedForm : public ::testing::TestWithParam<Case> {};

TEST_P(PlaneClosedForm, MatchesWithinTheRealError) {
  const Case c = GetParam();
  const float h = 0.5f, dmax = 1.25f;
  const Rgb plane_r(0.8f, 0.4f, 0.2f), rave(0.3f, 0.5f, 0.7f);
  const Scene scene = testing::plane_above(h, plane_r);
  EmbreeDevice device;
  const RayScene rs(device, scene);
  const auto falloff = make_falloff(c.rho);
  const uint32_t rays = 4096;
  const auto sampler = make_sampler(c.sampler, rays, 7);
  const ObscuranceEstimator est(rs, *falloff, *sampler, dmax, c.color_bleeding, rave);
  const std::array<std::vector<double>, 3> w = replicate(est, {0, 0, 0}, {0, 1, 0});
  const double a = h / dmax;
  // The ray origin sits offset_scale = 1e-5 above the point (accel/ray_scene.cpp): the closed
  // form of a plane up to 1e-5 nearer, plus float rounding.
  for (int ch = 0; ch < 3; ++ch) {
    const double open = c.color_bleeding ? rave[ch] : 1.0;
    const double r = c.color_bleeding ? plane_r[ch] : 1.0;
    const double exact = a * a * open + r * plane_hit_integral(c.rho, a);
    const double allowance = std::fabs(testing::plane_obscurance(c.rho, h - 1e-5, dmax, r, open) - exact) + 1e-6;
    EXPECT_TRUE(testing::mean_matches(w[ch], exact, allowance)) << "channel " << ch;
    // Power: every sampler but the two whose points are least even here (random, and systematic's
    // few latitudes, see sampling/integration_test.cpp) must catch a 2 % bias.
    const double power = c.sampler == "random" || c.sampler == "systematic" ? 0.05 : 0.01;
    EXPECT_LT(testing::mean_tolerance(w[ch], allowance), power * exact) << "the test must be able to fail";
  }
  EXPECT_EQ(est.estimate({0, 0, 0}, {0, 1, 0}, {0, 1, 0}, 42, Dim::Obscurance).rays, rays);
}

std::vector<Case> all_cases() {
  std::vector<Case> cases;
  for (const std::string& s : sampler_names())
    for (const char* r : {"sqrt", "step", "linear", "exp"})
      for (bool cb : {false, true}) cases.push_back({s, r, cb});
  return cases;
}

INSTANTIATE_TEST_SUITE_P(AllSamplersAndFalloffs, PlaneClosedForm, ::testing::ValuesIn(all_cases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return info.param.sampler + "_" + info.param.rho + (info.param.color_bleeding ? "_cb" : "");
                         });

// testing::sphere_obscurance gives the closed form.
TEST(SphereClosedForm, SqrtAndStep) {
  const float radius = 1.0f, dmax = 1.2f;
  const Rgb sphere_r(0.6f, 0.3f, 0.9f), rave(0.5f);
  const Scene scene = testing::sphere_inside(radius, sphere_r);
  EmbreeDevice device;
  const RayScene rs(device, scene);
  // A point on a facet near the equator, with the facet's inward normal.
  const TriangleMesh& mesh = scene.objects[0].mesh;
  const size_t tri = mesh.triangle_count() / 2 + 3;
  const Vec3 p0 = mesh.positions[mesh.indices[3 * tri]], p1 = mesh.positions[mesh.indices[3 * tri + 1]],
             p2 = mesh.positions[mesh.indices[3 * tri + 2]];
  const Vec3 p = (p0 + p1 + p2) / 3.0f;
  Vec3 n = normalize(cross(p1 - p0, p2 - p0));
  ASSERT_LT(dot(n, p), 0) << "inward sphere must face the centre";
  // Tessellation: with 512 x 256 segments the facets deviate from the sphere by at most
  // R (1 - cos(pi / 256)) = 7.5e-5 R, which moves b, and so W (|dW/db| <= 2b), by < 1e-4. The ray
  // origin sits offset_scale = 1.8e-5 off the facet, which shortens no chord by more than that:
  // W moves by under 2e-5 more.
  const double tessellation = 1.2e-4;
  for (const char* rho : {"sqrt", "step"}) {
    for (bool cb : {false, true}) {
      const auto falloff = make_falloff(rho);
      const auto sampler = make_sampler("stratified", 4096, 3);
      const ObscuranceEstimator est(rs, *falloff, *sampler, dmax, cb, rave);
      const std::array<std::vector<double>, 3> w = replicate(est, p, n);
      for (int ch = 0; ch < 3; ++ch) {
        const double open = cb ? rave[ch] : 1.0, r = cb ? sphere_r[ch] : 1.0;
        const double exact = testing::sphere_obscurance(rho, radius, dmax, r, open);
        EXPECT_TRUE(testing::mean_matches(w[ch], exact, tessellation)) << rho << " cb=" << cb;
        EXPECT_LT(testing::mean_tolerance(w[ch], tessellation), 0.01 * exact) << "a 2 % bias must fail";
      }
    }
  }
}

// The t quantiles behind every replica tolerance, against printed tables.
TEST(Replicas, StudentTQuantilesMatchTables) {
  EXPECT_NEAR(testing::student_t_quantile(0.001, 15), 4.073, 1e-3);
  EXPECT_NEAR(testing::student_t_quantile(0.01, 10), 3.169, 1e-3);
  EXPECT_NEAR(testing::student_t_quantile(0.05, 30), 2.042, 1e-3);
  EXPECT_NEAR(testing::student_t_quantile(1e-5, 1000000), 4.4172, 1e-3);  // the normal's
  EXPECT_NEAR(testing::student_t_tail(2.042, 30), 0.025, 1e-4);
}

TEST(OpenPlane, NothingWithinDmaxGivesRaveOrOne) {
  const Scene scene = testing::plane_above(-1.0f, Rgb(0.5f));  // the plane is below the point
  EmbreeDevice device;
  const RayScene rs(device, scene);
  const Rgb rave(0.25f, 0.5f, 0.75f);
  for (const char* rho : {"sqrt", "step", "exp", "linear"}) {
    const auto falloff = make_falloff(rho);
    const auto sampler = make_sampler("random", 256, 1);
    const ObscuranceEstimate off =
        ObscuranceEstimator(rs, *falloff, *sampler, 0.5f, false, rave).estimate({0, 0, 0}, {0, 1, 0}, {0, 1, 0}, 0, 0);
    const ObscuranceEstimate on =
        ObscuranceEstimator(rs, *falloff, *sampler, 0.5f, true, rave).estimate({0, 0, 0}, {0, 1, 0}, {0, 1, 0}, 0, 0);
    EXPECT_EQ(off.w, Rgb(1.0f)) << rho;
    EXPECT_EQ(on.w, rave) << rho;
    EXPECT_EQ(on.variance, Rgb(0.0f));
  }
}

TEST(Estimator, SameElementSameResultDifferentElementDifferent) {
  const Scene scene = testing::plane_above(0.3f, Rgb(0.7f));
  EmbreeDevice device;
  const RayScene rs(device, scene);
  const auto falloff = make_falloff("sqrt");
  const auto sampler = make_sampler("halton", 16, 9);
  const ObscuranceEstimator est(rs, *falloff, *sampler, 1.0f, true, Rgb(0.5f));
  const auto a = est.estimate({0, 0, 0}, {0, 1, 0}, {0, 1, 0}, 11, 0);
  const auto b = est.estimate({0, 0, 0}, {0, 1, 0}, {0, 1, 0}, 11, 0);
  const auto c = est.estimate({0, 0, 0}, {0, 1, 0}, {0, 1, 0}, 12, 0);
  EXPECT_EQ(a.w, b.w);
  EXPECT_NE(a.w, c.w);
}

TEST(Falloff, ShapesAndNames) {
  for (const std::string& name : falloff_names()) {
    const auto f = make_falloff(name);
    EXPECT_EQ(name, f->name());
    EXPECT_FLOAT_EQ((*f)(0.0f, 2.0f), 0.0f) << name;
    EXPECT_LE((*f)(1.999f, 2.0f), 1.0f) << name;
  }
  EXPECT_FLOAT_EQ((*make_falloff("sqrt"))(0.5f, 2.0f), 0.5f);
  EXPECT_FLOAT_EQ((*make_falloff("linear"))(0.5f, 2.0f), 0.25f);
  EXPECT_NEAR((*make_falloff("exp"))(2.0f, 2.0f), 1.0 - std::exp(-1.0), 1e-6);
  EXPECT_TRUE(make_falloff("step")->is_step());
  EXPECT_THROW(make_falloff("cubic"), InputError);
}

}  // namespace
}  // namespace obscura
