// Statistics for image regression tests (STYLE.md point 13): a reference stored as a per-pixel
// mean and variance over M independent renders (seeds), compared with the mean of N fresh ones by
// a per-pixel two-sample t-test with a stated false-alarm rate, plus a test of the whole image's
// mean shift. Independent seeds, not the per-sample variance: for quasi-random samplers the latter
// overstates the error of a pixel's mean many times over.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "core/rgb.h"

namespace obscura::test {

// Regularized incomplete beta function I_x(a, b), by its continued fraction (modified Lentz),
// using the symmetry I_x(a, b) = 1 - I_{1-x}(b, a) where the fraction converges slowly.
inline double incomplete_beta(double a, double b, double x) {
  if (x <= 0) return 0.0;
  if (x >= 1) return 1.0;
  if (x > (a + 1) / (a + b + 2)) return 1.0 - incomplete_beta(b, a, 1.0 - x);
  const double log_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  constexpr double kEps = 1e-15, kTiny = 1e-300;
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1);
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m < 10000; ++m) {
    // Even step, then odd step, of the continued fraction's coefficients.
    const double even = m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m));
    d = 1.0 + even * d;
    c = 1.0 + even / c;
    d = 1.0 / (std::fabs(d) < kTiny ? kTiny : d);
    c = std::fabs(c) < kTiny ? kTiny : c;
    h *= d * c;
    const double odd = -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1));
    d = 1.0 + odd * d;
    c = 1.0 + odd / c;
    d = 1.0 / (std::fabs(d) < kTiny ? kTiny : d);
    c = std::fabs(c) < kTiny ? kTiny : c;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1.0) < kEps) break;
  }
  return std::exp(log_front) * h / a;
}

// P(|T| >= t) for Student's t with `dof` degrees of freedom.
inline double student_t_two_sided_p(double t, double dof) {
  return incomplete_beta(dof / 2, 0.5, dof / (dof + t * t));
}

// The |t| exceeded with probability `alpha` (two-sided), by bisection on the tail.
inline double student_t_critical(double alpha, double dof) {
  double lo = 0, hi = 1e3;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (student_t_two_sided_p(mid, dof) > alpha ? lo : hi) = mid;
  }
  return hi;
}

// The smallest k with P(K > k) <= tail for K ~ Binomial(n, p).
inline size_t binomial_upper_bound(size_t n, double p, double tail) {
  double pmf = std::pow(1.0 - p, double(n)), cdf = pmf;
  size_t k = 0;
  while (1.0 - cdf > tail && k < n) {
    pmf *= double(n - k) / double(k + 1) * p / (1.0 - p);
    cdf += pmf;
    ++k;
  }
  return k;
}

// Mean and unbiased variance per pixel and channel of a stack of images of one layer.
struct PixelMoments {
  std::vector<Rgb> mean, variance;
  size_t samples = 0;  // images in the stack
};

inline PixelMoments pixel_moments(const std::vector<std::vector<Rgb>>& stack) {
  PixelMoments m;
  m.samples = stack.size();
  const size_t n = stack.empty() ? 0 : stack[0].size();
  m.mean.assign(n, Rgb(0.0f));
  m.variance.assign(n, Rgb(0.0f));
  for (size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      double sum = 0, sum2 = 0;
      for (const auto& image : stack) sum += image[i][c];
      const double mean = sum / double(stack.size());
      for (const auto& image : stack) sum2 += (image[i][c] - mean) * (image[i][c] - mean);
      m.mean[i][c] = float(mean);
      m.variance[i][c] = stack.size() > 1 ? float(sum2 / double(stack.size() - 1)) : 0.0f;
    }
  }
  return m;
}

// The verdict of comparing fresh renders with a reference, for one layer.
struct RegressionVerdict {
  double alpha = 0;               // per-pixel false-alarm rate
  double t_critical = 0;          // per channel, after the Bonferroni split over R, G, B
  size_t pixels_tested = 0;       // pixels that vary between seeds
  size_t flagged = 0;             // pixels whose |t| exceeds t_critical in some channel
  size_t flagged_allowed = 0;     // the most flagged pixels with P(more) <= the image tail
  size_t deterministic_mismatch = 0;  // pixels constant over the reference seeds that changed
  double mean_shift_z[3] = {0, 0, 0};  // per channel: the image mean's change, in its standard errors
  double mean_shift_limit = 0;
  std::vector<float> t_max;       // per pixel: the largest |t| over the channels (for the report)
  bool passed() const {
    return flagged <= flagged_allowed && deterministic_mismatch == 0 &&
           std::fabs(mean_shift_z[0]) <= mean_shift_limit && std::fabs(mean_shift_z[1]) <= mean_shift_limit &&
           std::fabs(mean_shift_z[2]) <= mean_shift_limit;
  }
};

// Two-sample t-test per pixel and channel with the pooled variance (the null hypothesis: both
// stacks come from one distribution per pixel). A pixel is flagged when some channel's |t|
// exceeds the critical value for alpha / 3, so its false-alarm rate is at most alpha (for normal
// pixel means). The image fails when more pixels are flagged than Binomial(pixels, alpha) exceeds
// with probability `image_tail`, when a pixel that never varied changed, or when some channel's
// image mean moved (a small shift everywhere) by more than `mean_shift_limit` standard errors.
// The image mean is a sum over independent pixels, so it is normal whatever the pixels'
// distribution; a mean of per-pixel t values would not be: for skewed pixels (path tracing) each
// t has a small bias of its own, which adds up over thousands of pixels.
inline RegressionVerdict compare_moments(const PixelMoments& reference, const PixelMoments& fresh, double alpha,
                                         double image_tail, double mean_shift_limit) {
  RegressionVerdict v;
  v.alpha = alpha;
  v.mean_shift_limit = mean_shift_limit;
  const double m = double(reference.samples), n = double(fresh.samples), dof = m + n - 2;
  v.t_critical = student_t_critical(alpha / 3, dof);
  v.t_max.assign(reference.mean.size(), 0.0f);
  double shift[3] = {0, 0, 0}, shift_variance[3] = {0, 0, 0};
  for (size_t i = 0; i < reference.mean.size(); ++i) {
    const Rgb& mr = reference.mean[i];
    const Rgb& mf = fresh.mean[i];
    bool varies = false;
    for (int c = 0; c < 3; ++c) varies = varies || reference.variance[i][c] > 0 || fresh.variance[i][c] > 0;
    if (!varies) {
      // The same value under every seed (background, a wall seen only by deterministic rays).
      for (int c = 0; c < 3; ++c)
        if (std::fabs(mr[c] - mf[c]) > 1e-6f * (1.0f + std::fabs(mr[c]))) {
          ++v.deterministic_mismatch;
          v.t_max[i] = std::numeric_limits<float>::infinity();
          break;
        }
      continue;
    }
    ++v.pixels_tested;
    float worst = 0;
    for (int c = 0; c < 3; ++c) {
      const double pooled = ((m - 1) * reference.variance[i][c] + (n - 1) * fresh.variance[i][c]) / dof;
      const double se = std::sqrt(pooled * (1 / m + 1 / n));
      const double t = se > 0 ? (mf[c] - mr[c]) / se : 0.0;
      shift[c] += mf[c] - mr[c];
      shift_variance[c] += se * se;
      worst = std::max(worst, float(std::fabs(t)));
    }
    v.t_max[i] = worst;
    if (worst > v.t_critical) ++v.flagged;
  }
  v.flagged_allowed = binomial_upper_bound(v.pixels_tested, alpha, image_tail);
  for (int c = 0; c < 3; ++c)
    v.mean_shift_z[c] = shift_variance[c] > 0 ? shift[c] / std::sqrt(shift_variance[c]) : 0.0;
  return v;
}

}  // namespace obscura::test
