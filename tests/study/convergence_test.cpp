// How fast each sampler's error falls with the number of obscurance rays N, on the analytic plane
// configuration (a point under an infinite parallel plane, W in closed form).
//
// For each N the MSE over E independent elements is a mean of E i.i.d. squared errors, so its
// standard error s is measured from their spread, and log MSE has standard error s / MSE (delta
// method; every N uses its own seed, so the points are independent). The log-log slope is fitted
// by least squares over N = 4, 9, 16, 25, 36, with its standard error propagated from those.
// "Falls at least as fast as 1/N" means slope <= -1 + z se, "faster" slope < -1 - z se, with
// z = 4 (one-sided false alarm rate 3e-5 per sampler).
//
// Pairwise ratios MSE(N1) / MSE(N2) >= N2 / N1 are NOT what holds for the low-discrepancy sets and
// are not asserted: Sobol' points are a (0, m, 2)-net at N = 4 and 16 but not at 9 or 25, so its
// MSE at 16 is several times lower than at 25 (measured: 4.4e-6 against 2.8e-5), and Halton's
// and R2's error also wobbles between counts. The trend is the claim, so the trend is tested.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "obscurance/estimator.h"
#include "sampling/hash.h"
#include "sampling/sampler.h"
#include "support/analytic_scenes.h"

namespace obscura {
namespace {

constexpr double kZ = 4;
constexpr uint64_t kElements = 6000;
const uint32_t kCounts[] = {4, 9, 16, 25, 36};

struct Mse {
  double mean, stderr_;
};

class PlaneConvergence : public ::testing::Test {
 protected:
  static constexpr float kH = 0.5f, kDmax = 1.25f;
  PlaneConvergence() : scene_(testing::plane_above(kH, Rgb(1.0f))), rs_(device_, scene_), falloff_(make_falloff("sqrt")) {}

  // W without colour bleeding, sqrt rho: a^2 + (4/3)(sqrt(a) - a^2), a = h / dmax.
  static double exact() {
    const double a = kH / kDmax;
    return a * a + 4.0 / 3.0 * (std::sqrt(a) - a * a);
  }

  Mse mse(const std::string& sampler, uint32_t n) const {
    const auto s = make_sampler(sampler, n, hash_combine(77, n));
    const ObscuranceEstimator est(rs_, *falloff_, *s, kDmax, false, Rgb(1.0f));
    double sum = 0, sum2 = 0;
    for (uint64_t e = 0; e < kElements; ++e) {
      const double err = est.estimate({0, 0, 0}, {0, 1, 0}, {0, 1, 0}, e, Dim::Obscurance).w.r - exact();
      sum += err * err;
      sum2 += err * err * err * err;
    }
    const double mean = sum / kElements;
    const double var = (sum2 / kElements - mean * mean) * kElements / (kElements - 1);
    return {mean, std::sqrt(var / kElements)};
  }

  EmbreeDevice device_;
  Scene scene_;
  RayScene rs_;
  std::unique_ptr<Falloff> falloff_;
};

struct Slope {
  double value, stderr_;
};

// Least-squares slope of log MSE against log N, and its standard error from the points' own.
Slope fit_slope(const std::map<uint32_t, Mse>& m) {
  double mean_x = 0;
  for (const auto& [n, e] : m) mean_x += std::log(n) / m.size();
  double sxx = 0, sxy = 0, var = 0;
  for (const auto& [n, e] : m) {
    const double dx = std::log(n) - mean_x;
    sxx += dx * dx;
    sxy += dx * std::log(e.mean);
  }
  for (const auto& [n, e] : m) {
    const double dx = std::log(n) - mean_x, sigma = e.stderr_ / e.mean;
    var += dx * dx * sigma * sigma;
  }
  return {sxy / sxx, std::sqrt(var) / sxx};
}

TEST_F(PlaneConvergence, EverySamplerFallsAtLeastAsFastAsOneOverN) {
  for (const std::string& name : sampler_names()) {
    std::map<uint32_t, Mse> m;
    for (uint32_t n : kCounts) m[n] = mse(name, n);
    const Slope s = fit_slope(m);
    EXPECT_LE(s.value, -1 + kZ * s.stderr_) << name << " slope " << s.value << " +- " << s.stderr_;
    EXPECT_LT(s.stderr_, 0.1) << name << ": the test must be able to fail";
    ::testing::Test::RecordProperty(name + "_loglog_slope", std::to_string(s.value));
    std::printf("%-11s slope %.2f +- %.3f\n", name.c_str(), s.value, s.stderr_);
  }
}

TEST_F(PlaneConvergence, StratifiedAndLowDiscrepancyFallFaster) {
  // Systematic sampling is not in this list: on an integrand of the latitude only, its
  // n2 = sqrt(N) rows share one offset, a 1-D systematic estimate with sqrt(N) points, whose MSE
  // for a smooth non-periodic integrand falls as 1/n2^2 = 1/N asymptotically (measured here over
  // 4..36: slope -1.2, not guaranteed to stay below -1 with margin).
  for (const char* name : {"stratified", "halton", "sobol", "r2"}) {
    std::map<uint32_t, Mse> m;
    for (uint32_t n : kCounts) m[n] = mse(name, n);
    const Slope s = fit_slope(m);
    EXPECT_LT(s.value, -1 - kZ * s.stderr_) << name << " slope " << s.value << " +- " << s.stderr_;
  }
}

}  // namespace
}  // namespace obscura
