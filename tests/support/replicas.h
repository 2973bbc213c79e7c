// Honest tolerances for Monte Carlo tests whatever the sampler, from independent replicas.
//
// An estimate's own standard error (the per-ray sample variance over the ray count) is the error
// of independent rays. The points of the stratified, Halton, Sobol' and R2 samplers are not
// independent: on the smooth integrands of the closed-form scenes their estimates err 10-1000x
// less than that, so a test allowing k such standard errors lets a bias of a few percent pass.
// Every (seed, element) of a sampler has its own randomisation (jitter, Cranley-Patterson
// rotation, Owen scrambling: sampling/README.md), so estimates of one quantity made with K
// different elements are K independent, unbiased estimates, and their spread is an unbiased
// estimate of the real error, for structured and random samplers alike. Tolerances are Student t
// quantiles of that spread at a stated false-alarm rate (assuming the replicas' errors are close
// to normal, as means of thousands of rays are).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace obscura::testing {

// Two-sided false-alarm rate of one comparison (4.4 sigma of a normal).
constexpr double kFalseAlarm = 1e-5;

// P(T > t) for Student's t with `dof` degrees of freedom, t >= 0: the density integrated by
// Simpson's rule after s = t / u, which maps (t, inf) onto (0, 1] with a smooth integrand.
inline double student_t_tail(double t, int dof) {
  const double nu = dof;
  const double log_norm = std::lgamma((nu + 1) / 2) - std::lgamma(nu / 2) - 0.5 * std::log(nu * M_PI);
  auto density = [&](double s) { return std::exp(log_norm - (nu + 1) / 2 * std::log1p(s * s / nu)); };
  if (t < 0) return 1 - student_t_tail(-t, dof);
  if (t == 0) return 0.5;
  const int n = 4000;  // even
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const double u = double(i) / n;
    const double g = u == 0 ? 0.0 : density(t / u) * t / (u * u);
    sum += g * (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2));
  }
  return sum / (3.0 * n);
}

// The t with P(|T| > t) = two_sided for Student's t with `dof` degrees of freedom (bisection).
inline double student_t_quantile(double two_sided, int dof) {
  double lo = 0, hi = 1e4;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (2 * student_t_tail(mid, dof) > two_sided ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

struct ReplicaStats {
  double mean = 0, sd = 0;  // sample mean and sample standard deviation of the replicas
  size_t count = 0;
  double standard_error() const { return sd / std::sqrt(double(count)); }
};

inline ReplicaStats replica_stats(const std::vector<double>& values) {
  ReplicaStats r;
  r.count = values.size();
  for (double v : values) r.mean += v;
  r.mean /= double(r.count);
  double ss = 0;
  for (double v : values) ss += (v - r.mean) * (v - r.mean);
  r.sd = r.count > 1 ? std::sqrt(ss / double(r.count - 1)) : 0.0;
  return r;
}

// The tolerance mean_matches allows: the t quantile of the mean's error plus `allowance` (a
// derived bound on deterministic errors: tessellation, ray offsets).
inline double mean_tolerance(const std::vector<double>& replicas, double allowance = 0, double false_alarm = kFalseAlarm) {
  const ReplicaStats r = replica_stats(replicas);
  return student_t_quantile(false_alarm, int(r.count) - 1) * r.standard_error() + allowance;
}

// The mean of independent replicas is within its t tolerance of `exact`.
inline ::testing::AssertionResult mean_matches(const std::vector<double>& replicas, double exact, double allowance = 0,
                                               double false_alarm = kFalseAlarm) {
  if (replicas.size() < 8) return ::testing::AssertionFailure() << "too few replicas (" << replicas.size() << ")";
  const ReplicaStats r = replica_stats(replicas);
  const double tolerance = mean_tolerance(replicas, allowance, false_alarm);
  std::ostringstream what;
  what << "mean of " << r.count << " replicas " << r.mean << " vs exact " << exact << ": off by " << r.mean - exact
       << ", tolerance " << tolerance << " (" << r.standard_error() << " standard error of the mean)";
  if (std::fabs(r.mean - exact) <= tolerance) return ::testing::AssertionSuccess() << what.str();
  return ::testing::AssertionFailure() << what.str();
}

// Every replica is within its own t tolerance of `exact`: replica i against the spread of the
// others (so the two are independent and (x_i - exact) / s_-i is exactly t with n - 2 degrees of
// freedom for normal errors), at false_alarm / n each so that the whole set has false_alarm.
inline ::testing::AssertionResult each_matches(const std::vector<double>& replicas, double exact, double allowance = 0,
                                               double false_alarm = kFalseAlarm) {
  const size_t n = replicas.size();
  if (n < 8) return ::testing::AssertionFailure() << "too few replicas (" << n << ")";
  const ReplicaStats r = replica_stats(replicas);
  const double t = student_t_quantile(false_alarm / double(n), int(n) - 2);
  for (size_t i = 0; i < n; ++i) {
    const double d = replicas[i] - r.mean;
    const double ss_others = std::max(0.0, (r.count - 1) * r.sd * r.sd - d * d * double(n) / double(n - 1));
    const double s_others = std::sqrt(ss_others / double(n - 2));
    const double tolerance = t * s_others + allowance;
    if (!(std::fabs(replicas[i] - exact) <= tolerance))
      return ::testing::AssertionFailure() << "replica " << i << " of " << n << ": " << replicas[i] << " vs exact "
                                           << exact << ", tolerance " << tolerance;
  }
  return ::testing::AssertionSuccess();
}

}  // namespace obscura::testing
