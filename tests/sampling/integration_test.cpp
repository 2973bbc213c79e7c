// Monte Carlo estimates with each sampler: the cosine pdf cancels exactly for f = cos(theta) / pi,
// E[cos(theta)] = 2/3 under it, and the structured samplers reduce variance.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "sampling/sampler.h"
#include "sampling/warp.h"

namespace obscura {
namespace {

TEST(Integration, ConstantEstimatorIsExact) {
  // Integral over the hemisphere of cos(theta) / pi is 1; with the cosine pdf every sample's
  // estimate f / pdf is 1, and cos(theta) / pdf is pi.
  for (const std::string& name : sampler_names()) {
    const auto s = make_sampler(name, 16, 3);
    for (uint64_t e = 0; e < 2000; ++e)
      for (uint32_t i = 0; i < 16; ++i) {
        const Vec3 w = cosine_hemisphere(s->get_2d(e, i, Dim::Obscurance));
        const float pdf = cosine_hemisphere_pdf(w.z);
        ASSERT_GT(pdf, 0) << name;
        ASSERT_NEAR((w.z * std::numbers::inv_pi_v<float>) / pdf, 1.0f, 1e-6f) << name;
        ASSERT_NEAR(w.z / pdf, std::numbers::pi_v<float>, 1e-5f) << name;
      }
  }
}

struct Estimate {
  double mean, variance_per_element;
};

// Per element: mean of f over `count` cosine-distributed directions. Returns the mean over
// elements and the variance of the per-element estimates (elements are independent).
template <class F>
Estimate estimate(const Sampler& s, uint64_t elements, F f) {
  double sum = 0, sum_sq = 0;
  for (uint64_t e = 0; e < elements; ++e) {
    double acc = 0;
    for (uint32_t i = 0; i < s.count(); ++i) acc += f(cosine_hemisphere(s.get_2d(e, i, Dim::Obscurance)));
    const double est = acc / s.count();
    sum += est;
    sum_sq += est * est;
  }
  const double mean = sum / elements;
  return {mean, (sum_sq / elements - mean * mean) * elements / (elements - 1)};
}

double cos_theta(Vec3 w) { return w.z; }

// sin^2 cos^2 theta (1 + x): smooth, vanishing at the pole and at the horizon. Under the cosine
// pdf sin^2 theta is uniform, so its mean is E[y (1 - y)] = 1/6 (the x term averages out).
double pole_horizon_bump(Vec3 w) { return (1 - double{w.z} * w.z) * w.z * w.z * (1 + w.x); }

constexpr uint64_t kElements = 20000;

std::map<std::string, double> check_mean_and_collect_variance(double exact, double (*f)(Vec3)) {
  std::map<std::string, double> variance;
  for (const std::string& name : sampler_names())
    for (uint32_t count : {16u, 5u}) {
      const auto s = make_sampler(name, count, 12345);
      const Estimate est = estimate(*s, kElements, f);
      const double standard_error = std::sqrt(est.variance_per_element / kElements);
      EXPECT_NEAR(est.mean, exact, 4 * standard_error) << name << " count " << count;
      if (count == 16) variance[name] = est.variance_per_element;
    }
  for (const auto& [name, v] : variance)
    ::testing::Test::RecordProperty(name + "_variance_ratio_to_random", std::to_string(v / variance["random"]));
  return variance;
}

TEST(Integration, MeanCosThetaIsTwoThirds) {
  std::map<std::string, double> variance = check_mean_and_collect_variance(2.0 / 3, cos_theta);
  for (const char* name : {"stratified", "halton"})
    EXPECT_LT(variance[name], variance["random"])
        << name << " " << variance[name] << " vs random " << variance["random"];

  // cos(theta) depends on the latitude coordinate only, where a 4 x 4 systematic grid has just 4
  // points sharing one offset, and it is not periodic (1 at the pole, 0 at the horizon): then 4
  // systematic points do worse than 16 random ones (about 1/(12 * 16) against (1/2 - 4/9) / 16).
  // So instead of "below random", check the systematic variance against its exact value,
  // Var_xi[(1/4) sum_r sqrt(1 - (r + xi) / 4)], by quadrature.
  double m1 = 0, m2 = 0;
  const int steps = 200000;
  for (int k = 0; k < steps; ++k) {
    const double xi = (k + 0.5) / steps;
    double g = 0;
    for (int r = 0; r < 4; ++r) g += std::sqrt(1 - (r + xi) / 4) / 4;
    m1 += g / steps;
    m2 += g * g / steps;
  }
  const double exact_systematic = m2 - m1 * m1;
  EXPECT_NEAR(m1, 2.0 / 3, 1e-6);
  EXPECT_NEAR(variance["systematic"] / exact_systematic, 1.0, 0.05)
      << variance["systematic"] << " vs " << exact_systematic;
}

TEST(Integration, StructuredSamplersBeatRandomOnASmoothIntegrand) {
  std::map<std::string, double> variance = check_mean_and_collect_variance(1.0 / 6, pole_horizon_bump);
  for (const char* name : {"systematic", "stratified", "halton"})
    EXPECT_LT(variance[name], 0.5 * variance["random"])
        << name << " " << variance[name] << " vs random " << variance["random"];
}

}  // namespace
}  // namespace obscura
