// Chi-square goodness of fit of the warps driven by every sampler.
//
// One point per element (index = element % count, so every index is exercised): points of one
// element are dependent by design (a shifted lattice for systematic and Halton), and pooling all
// of them makes the bin counts over-dispersed, so a correct systematic sampler would fail a
// pooled test at p < 1e-3 about one seed in ten (measured). Different elements are independent,
// which makes the counts below exactly multinomial. The within-element structure is tested
// directly in sampler_test.cpp (one point per cell).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "sampling/chi2.h"
#include "sampling/sampler.h"
#include "sampling/warp.h"

namespace obscura {
namespace {

constexpr double kMinP = 1e-3;
constexpr double kTwoPi = 2 * std::numbers::pi;

double azimuth01(Vec3 w) {
  double phi = std::atan2(double{w.y}, double{w.x});
  if (phi < 0) phi += kTwoPi;
  return std::min(phi / kTwoPi, std::nextafter(1.0, 0.0));
}

int bin_of(double v, int bins) { return std::clamp(static_cast<int>(v * bins), 0, bins - 1); }

// Bins `points` samples of `bin(u)` (u from the sampler, one per element) into `bins`
// equal-probability bins and returns the chi-square p-value.
double equal_bin_p_value(const Sampler& s, uint32_t dim, uint64_t points, int bins,
                         const std::function<int(Vec2)>& bin) {
  std::vector<double> observed(bins, 0);
  for (uint64_t e = 0; e < points; ++e) observed[bin(s.get_2d(e, static_cast<uint32_t>(e % s.count()), dim))] += 1;
  const std::vector<double> expected(bins, double(points) / bins);
  return test::chi2_test(observed, expected).p_value;
}

// Cosine-weighted directions: cos^2(theta) and phi / 2 pi are both uniform on [0,1).
int cosine_bin(Vec2 u) {
  const Vec3 w = cosine_hemisphere(u);
  return bin_of(double{w.z} * w.z, 10) * 20 + bin_of(azimuth01(w), 20);
}

class WarpChi2 : public ::testing::TestWithParam<std::string> {};

TEST_P(WarpChi2, CosineHemisphere) {
  for (uint32_t count : {16u, 5u}) {
    const auto s = make_sampler(GetParam(), count, 20240601);
    for (uint32_t dim : {uint32_t{Dim::Obscurance}, Dim::Obscurance + Dim::kDimsPerBounce}) {
      const double p = equal_bin_p_value(*s, dim, 20000ull * count, 200, cosine_bin);
      EXPECT_GT(p, kMinP) << "count " << count << " dim " << dim;
    }
  }
}

TEST_P(WarpChi2, UniformSphere) {
  // Equal-area bins: z uniform on [-1,1], phi uniform.
  const auto s = make_sampler(GetParam(), 16, 77);
  const double p = equal_bin_p_value(*s, Dim::LightPoint, 320000, 200, [](Vec2 u) {
    const Vec3 w = uniform_sphere(u);
    return bin_of((double{w.z} + 1) / 2, 10) * 20 + bin_of(azimuth01(w), 20);
  });
  EXPECT_GT(p, kMinP);
}

// Splits the triangle into m^2 congruent sub-triangles of equal area, in barycentric coordinates:
// (i, j) with i + j < m, lower (frac sum < 1) or upper.
int triangle_bin(Vec2 b, int m) {
  const double x = b.x * m, y = b.y * m;
  const int i = std::clamp(static_cast<int>(x), 0, m - 1), j = std::clamp(static_cast<int>(y), 0, m - 1 - i);
  const bool upper = (x - i) + (y - j) >= 1 && i + j < m - 1;
  return (i * m + j) * 2 + (upper ? 1 : 0);
}

TEST_P(WarpChi2, UniformTriangle) {
  const int m = 8;
  const auto s = make_sampler(GetParam(), 16, 99);
  std::vector<double> observed(m * m * 2, 0), expected(m * m * 2, 0);
  const uint64_t points = 320000;
  for (uint64_t e = 0; e < points; ++e) {
    const Vec2 b = uniform_triangle(s->get_2d(e, static_cast<uint32_t>(e % 16), Dim::LightPoint));
    ASSERT_TRUE(b.x >= 0 && b.y >= 0 && b.x + b.y <= 1) << b.x << " " << b.y;
    observed[triangle_bin(b, m)] += 1;
  }
  for (int i = 0; i < m; ++i)
    for (int j = 0; i + j < m; ++j) {
      expected[(i * m + j) * 2] = double(points) / (m * m);
      if (i + j < m - 1) expected[(i * m + j) * 2 + 1] = double(points) / (m * m);
    }
  EXPECT_GT(test::chi2_test(observed, expected).p_value, kMinP);
}

TEST_P(WarpChi2, OneDimensional) {
  for (uint32_t count : {16u, 5u}) {
    const auto s = make_sampler(GetParam(), count, 5);
    std::vector<double> observed(50, 0);
    const uint64_t points = 20000ull * count;
    for (uint64_t e = 0; e < points; ++e)
      observed[bin_of(s->get_1d(e, static_cast<uint32_t>(e % count), Dim::RussianRoulette), 50)] += 1;
    EXPECT_GT(test::chi2_test(observed, std::vector<double>(50, double(points) / 50)).p_value, kMinP) << count;
  }
}

INSTANTIATE_TEST_SUITE_P(AllSamplers, WarpChi2, ::testing::ValuesIn(sampler_names()),
                         [](const auto& info) { return info.param; });

TEST(Warp, CosineHemisphereIsUnitAndAboveHorizon) {
  for (float x : {0.0f, 0.3f, 0.9999999f})
    for (float y : {0.0f, 0.5f, 0x1.fffffep-1f}) {
      const Vec3 w = cosine_hemisphere({x, y});
      EXPECT_NEAR(length(w), 1.0f, 1e-6f);
      EXPECT_GT(w.z, 0.0f);
    }
  EXPECT_EQ(cosine_hemisphere_pdf(-0.1f), 0.0f);
  EXPECT_FLOAT_EQ(cosine_hemisphere_pdf(1.0f), std::numbers::inv_pi_v<float>);
  EXPECT_FLOAT_EQ(uniform_sphere_pdf(), 0.25f * std::numbers::inv_pi_v<float>);
}

TEST(Warp, CosineHemisphereMatchesEquation47) {
  // phi = 2 pi xi1, theta = arcsin sqrt(xi2).
  const Vec2 u{0.125f, 0.25f};
  const Vec3 w = cosine_hemisphere(u);
  EXPECT_NEAR(std::atan2(w.y, w.x), 2 * std::numbers::pi * 0.125, 1e-6);
  EXPECT_NEAR(std::acos(w.z), std::asin(std::sqrt(0.25)), 1e-6);
}

}  // namespace
}  // namespace obscura

namespace obscura {
namespace {
// The polynomial sin/cos of the hemisphere mapping against libm over the whole unit interval.
TEST(Warp, SincosTwoPiMatchesLibm) {
  float worst = 0;
  for (int i = 0; i < 1 << 20; ++i) {
    const float t = std::min(i / float(1 << 20), 0x1.fffffep-1f);
    float s, c;
    sincos_2pi(t, &s, &c);
    const double phi = 2 * 3.14159265358979323846 * double(t);
    worst = std::max({worst, float(std::fabs(s - std::sin(phi))), float(std::fabs(c - std::cos(phi)))});
  }
  EXPECT_LT(worst, 4e-7f);
}
}  // namespace
}  // namespace obscura
