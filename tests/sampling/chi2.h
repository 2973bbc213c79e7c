// Pearson chi-square goodness-of-fit test with its p-value, for testing sampling routines
// (STYLE.md point 12). Header-only so any test executable can include it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace obscura::test {

// Regularized upper incomplete gamma function Q(a, x) = Gamma(a, x) / Gamma(a), a > 0, x >= 0.
// Power series for P = 1 - Q when x < a + 1, else a continued fraction for Q evaluated with the
// modified Lentz method (both as in Numerical Recipes, section 6.2).
inline double gamma_q(double a, double x) {
  if (x <= 0) return 1.0;
  const double log_prefix = a * std::log(x) - x - std::lgamma(a);
  constexpr double kEps = 1e-15;
  if (x < a + 1) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 100000 && std::fabs(term) > std::fabs(sum) * kEps; ++n) {
      term *= x / (a + n);
      sum += term;
    }
    return std::clamp(1.0 - sum * std::exp(log_prefix), 0.0, 1.0);
  }
  constexpr double kTiny = std::numeric_limits<double>::min() / kEps;
  double b = x + 1 - a, c = 1 / kTiny, d = 1 / b, h = d;
  for (int n = 1; n < 100000; ++n) {
    const double an = -n * (n - a);
    b += 2;
    d = an * d + b;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1) < kEps) break;
  }
  return std::clamp(std::exp(log_prefix) * h, 0.0, 1.0);
}

inline double gamma_p(double a, double x) { return 1.0 - gamma_q(a, x); }

// P(X >= statistic) for X chi-square distributed with `dof` degrees of freedom.
inline double chi2_survival(double statistic, double dof) { return gamma_q(dof / 2, statistic / 2); }
inline double chi2_cdf(double statistic, double dof) { return gamma_p(dof / 2, statistic / 2); }

struct Chi2Result {
  double statistic = 0;
  int dof = 0;
  double p_value = 1;  // probability of a statistic at least this large if the model is right
};

// Compares observed counts with expected counts (same total). Bins expecting fewer than
// `min_expected` samples are pooled into one (the chi-square approximation needs about 5 per
// bin). A sample in a bin expecting none gives p = 0.
inline Chi2Result chi2_test(const std::vector<double>& observed, const std::vector<double>& expected,
                            double min_expected = 5) {
  Chi2Result r;
  double pooled_obs = 0, pooled_exp = 0;
  int bins = 0;
  for (size_t i = 0; i < observed.size() && i < expected.size(); ++i) {
    if (expected[i] <= 0) {
      if (observed[i] > 0) return {std::numeric_limits<double>::infinity(), 0, 0.0};
      continue;
    }
    if (expected[i] < min_expected) {
      pooled_obs += observed[i];
      pooled_exp += expected[i];
      continue;
    }
    const double diff = observed[i] - expected[i];
    r.statistic += diff * diff / expected[i];
    ++bins;
  }
  if (pooled_exp > 0) {
    const double diff = pooled_obs - pooled_exp;
    r.statistic += diff * diff / pooled_exp;
    ++bins;
  }
  r.dof = bins - 1;
  r.p_value = r.dof > 0 ? chi2_survival(r.statistic, r.dof) : 1.0;
  return r;
}

}  // namespace obscura::test
