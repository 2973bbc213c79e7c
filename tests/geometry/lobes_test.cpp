// The lobe choice and the dielectric sampling that every integrator shares (geometry/lobes.h):
// lobe probabilities by exact counting over a uniform grid of u and by a chi-square test on a
// sampler's own lobe dimension; Fresnel reflection probabilities against the angle form of the
// Fresnel equations (an independent formulation), Snell's law, and total internal reflection.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "geometry/dielectric.h"
#include "geometry/lobes.h"
#include "sampling/chi2.h"
#include "sampling/sampler.h"

namespace obscura {
namespace {

constexpr int kLobes = 6;  // Lobe::kDiffuse .. Lobe::kAbsorbed

std::array<double, kLobes> expected_probabilities(const LobeFractions& f) {
  return {f.diffuse, f.specular, f.transparent, f.translucent, f.glossy, std::max(0.0, 1.0 - double(f.sum()))};
}

const LobeFractions kFractions[] = {
    {1, 0, 0, 0},          {0, 1, 0, 0},         {0, 0, 1, 0},       {0, 0, 0, 1},
    {0.5f, 0.5f, 0, 0},    {0.2f, 0.3f, 0.1f, 0.4f}, {0.1f, 0, 0.6f, 0}, {0, 0.05f, 0.95f, 0},
    {0.7f, 0, 0, 0.3f},    {0, 0, 0, 0},         {0.25f, 0.25f, 0.25f, 0.2f},
    {0, 0, 0, 0, 1},       {0.3f, 0.1f, 0, 0.1f, 0.4f}, {0.5f, 0, 0, 0, 0.25f},
};

// u at the centres of n equal cells of [0, 1): each lobe's count is its fraction x n, up to the
// one cell its interval boundaries cut.
TEST(ChooseLobe, ExactCountsOverAUniformGridAreTheFractions) {
  const int n = 1 << 20;
  for (const LobeFractions& f : kFractions) {
    std::array<double, kLobes> count{};
    for (int k = 0; k < n; ++k) ++count[int(choose_lobe(f, (k + 0.5f) / n))];
    const std::array<double, kLobes> p = expected_probabilities(f);
    for (int l = 0; l < kLobes; ++l) {
      EXPECT_NEAR(count[l] / n, p[l], 2.0 / n) << "lobe " << l << " of {" << f.diffuse << ", " << f.specular << ", "
                                               << f.transparent << ", " << f.translucent << "}";
      if (p[l] == 0) EXPECT_EQ(count[l], 0) << "a lobe of fraction 0 is never chosen";
    }
  }
}

// The order is diffuse, specular, transparent, translucent, glossy, absorbed: the same u picks the
// same lobe in every integrator.
TEST(ChooseLobe, IntervalsFollowTheFixedOrder) {
  const LobeFractions f{0.2f, 0.3f, 0.1f, 0.2f, 0.1f};
  EXPECT_EQ(choose_lobe(f, 0.0f), Lobe::kDiffuse);
  EXPECT_EQ(choose_lobe(f, 0.19f), Lobe::kDiffuse);
  EXPECT_EQ(choose_lobe(f, 0.21f), Lobe::kSpecular);
  EXPECT_EQ(choose_lobe(f, 0.55f), Lobe::kTransparent);
  EXPECT_EQ(choose_lobe(f, 0.65f), Lobe::kTranslucent);
  EXPECT_EQ(choose_lobe(f, 0.81f), Lobe::kGlossy);
  EXPECT_EQ(choose_lobe(f, 0.91f), Lobe::kAbsorbed);
  EXPECT_EQ(choose_lobe(f, 0.99999994f), Lobe::kAbsorbed);
}

// The scaled choice: lobe i with probability f_i / sum, never absorbed, even for u just below 1.
TEST(ChooseLobe, ScaledChoiceIsProportionalAndNeverAbsorbed) {
  const int n = 1 << 20;
  for (const LobeFractions& f : kFractions) {
    if (f.sum() == 0) {
      EXPECT_EQ(choose_lobe_scaled(f, 0.5f), Lobe::kAbsorbed);
      continue;
    }
    std::array<double, kLobes> count{};
    for (int k = 0; k < n; ++k) ++count[int(choose_lobe_scaled(f, (k + 0.5f) / n))];
    const std::array<double, kLobes> p = expected_probabilities(f);
    for (int l = 0; l < 5; ++l) EXPECT_NEAR(count[l] / n, p[l] / f.sum(), 2.0 / n) << "lobe " << l;
    EXPECT_EQ(count[int(Lobe::kAbsorbed)], 0);
    EXPECT_NE(choose_lobe_scaled(f, 0.99999994f), Lobe::kAbsorbed);
  }
  // Only the delta lobes of a half-diffuse, 0.3 mirror, 0.2 glass material: 3 : 2.
  const LobeFractions delta{0, 0.3f, 0.2f, 0};
  EXPECT_EQ(choose_lobe_scaled(delta, 0.59f), Lobe::kSpecular);
  EXPECT_EQ(choose_lobe_scaled(delta, 0.61f), Lobe::kTransparent);
}

// Chosen with a sampler's lobe dimension (independent random points), the counts pass a
// chi-square test against the fractions.
TEST(ChooseLobe, ChiSquareWithTheRandomSamplersLobeDimension) {
  const uint32_t n = 200000;
  const auto sampler = make_sampler("random", n, 17);
  const LobeFractions f{0.2f, 0.3f, 0.1f, 0.25f};
  std::vector<double> observed(kLobes, 0), expected(kLobes);
  for (uint32_t k = 0; k < n; ++k) ++observed[int(choose_lobe(f, sampler->get_1d(5, k, Dim::LobeChoice)))];
  const std::array<double, kLobes> p = expected_probabilities(f);
  for (int l = 0; l < kLobes; ++l) expected[l] = p[l] * n;
  const test::Chi2Result r = test::chi2_test(observed, expected);
  EXPECT_GT(r.p_value, 1e-5) << "chi2 " << r.statistic << " dof " << r.dof;
  // The test can fail: the same counts against fractions off by 0.01.
  std::vector<double> wrong = expected;
  wrong[0] += 0.01 * n;
  wrong[1] -= 0.01 * n;
  EXPECT_LT(test::chi2_test(observed, wrong).p_value, 1e-5);
}

// Fresnel reflectance of unpolarised light by the angle form: Rs = sin^2(ti - tt) / sin^2(ti + tt),
// Rp = tan^2(ti - tt) / tan^2(ti + tt), with n1 sin(ti) = n2 sin(tt).
double fresnel_by_angles(double theta_i, double n1, double n2) {
  if (theta_i == 0) return std::pow((n1 - n2) / (n1 + n2), 2);
  const double s = n1 / n2 * std::sin(theta_i);
  if (s >= 1) return 1;
  const double theta_t = std::asin(s);
  const double rs = std::pow(std::sin(theta_i - theta_t) / std::sin(theta_i + theta_t), 2);
  const double rp = std::pow(std::tan(theta_i - theta_t) / std::tan(theta_i + theta_t), 2);
  return 0.5 * (rs + rp);
}

Vec3 direction_at(double theta) { return {float(std::sin(theta)), float(std::cos(theta)), 0}; }

// The fraction of a uniform grid of u that reflects is the Fresnel reflectance, entering the
// glass from the front and leaving it from the back, below the critical angle.
TEST(SampleDielectric, ReflectsWithTheFresnelProbability) {
  const Vec3 n(0, 1, 0);
  const int cells = 1 << 16;
  for (double degrees : {0.0, 20.0, 40.0, 60.0, 80.0}) {
    const double theta = degrees * M_PI / 180;
    for (bool front : {true, false}) {
      const double n1 = front ? 1.0 : 1.5, n2 = front ? 1.5 : 1.0;
      if (!front && std::sin(theta) * n1 / n2 >= 1) continue;  // total internal reflection: below
      int reflected = 0;
      for (int k = 0; k < cells; ++k) reflected += sample_dielectric(direction_at(theta), n, front, 1.5f, (k + 0.5f) / cells).reflected;
      const double exact = fresnel_by_angles(theta, n1, n2);
      EXPECT_NEAR(double(reflected) / cells, exact, 1e-5 + 2.0 / cells) << degrees << " degrees, front " << front;
      EXPECT_NEAR(fresnel_dielectric(float(std::cos(theta)), float(n2 / n1)), exact, 1e-5);
    }
  }
  // Normal incidence on glass: ((1.5 - 1) / (1.5 + 1))^2 = 0.04.
  EXPECT_TRUE(sample_dielectric(n, n, true, 1.5f, 0.039f).reflected);
  EXPECT_FALSE(sample_dielectric(n, n, true, 1.5f, 0.041f).reflected);
}

// Refracted directions obey Snell's law on the other side; reflected ones mirror wo.
TEST(SampleDielectric, SnellAndMirrorDirections) {
  const Vec3 n(0, 1, 0);
  for (double degrees : {0.0, 30.0, 41.0, 60.0, 89.0}) {
    const double theta = degrees * M_PI / 180;
    const Vec3 wo = direction_at(theta);
    for (bool front : {true, false}) {
      const double n1 = front ? 1.0 : 1.5, n2 = front ? 1.5 : 1.0;
      const DielectricSample r = sample_dielectric(wo, n, front, 1.5f, 0.999999f);  // refracts unless TIR
      if (std::sin(theta) * n1 / n2 >= 1) {
        EXPECT_TRUE(r.reflected) << degrees;
        continue;
      }
      ASSERT_FALSE(r.reflected) << degrees << " front " << front;
      EXPECT_NEAR(length(r.direction), 1.0, 1e-6);
      EXPECT_LT(r.direction.y, 0) << "into the other side";
      // n1 sin(ti) = n2 sin(tt), and the tangential part points away from wo's.
      EXPECT_NEAR(n1 * std::sin(theta), -n2 * r.direction.x, 1e-5) << degrees << " front " << front;
      EXPECT_NEAR(r.direction.z, 0, 1e-7);
      const DielectricSample m = sample_dielectric(wo, n, front, 1.5f, 0.0f);
      ASSERT_TRUE(m.reflected);
      EXPECT_NEAR(m.direction.x, -wo.x, 1e-6);
      EXPECT_NEAR(m.direction.y, wo.y, 1e-6);
    }
  }
}

// Leaving glass beyond the critical angle asin(1 / 1.5) = 41.81 degrees, every u reflects; just
// below it, most refract. Index 1 neither reflects nor bends.
TEST(SampleDielectric, TotalInternalReflectionAndIndexOne) {
  const Vec3 n(0, 1, 0);
  const double critical = std::asin(1 / 1.5);
  for (double offset : {0.01, 0.2, 0.6}) {
    const Vec3 wo = direction_at(critical + offset);
    for (float u : {0.0f, 0.5f, 0.999999f}) {
      const DielectricSample s = sample_dielectric(wo, n, false, 1.5f, u);
      EXPECT_TRUE(s.reflected) << offset << " " << u;
      EXPECT_NEAR(s.direction.x, -wo.x, 1e-6);
      EXPECT_NEAR(s.direction.y, wo.y, 1e-6);
    }
  }
  EXPECT_FALSE(sample_dielectric(direction_at(critical - 0.05), n, false, 1.5f, 0.5f).reflected);
  for (double degrees : {0.0, 45.0, 80.0}) {
    const Vec3 wo = direction_at(degrees * M_PI / 180);
    for (bool front : {true, false}) {
      const DielectricSample s = sample_dielectric(wo, n, front, 1.0f, 1e-6f);
      EXPECT_FALSE(s.reflected);
      EXPECT_NEAR(s.direction.x, -wo.x, 1e-6);
      EXPECT_NEAR(s.direction.y, -wo.y, 1e-6);
    }
  }
}

}  // namespace
}  // namespace obscura
