#include "sampling/distribution.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace obscura {

Distribution1D::Distribution1D(std::vector<double> weights) : weights_(std::move(weights)) {
  if (weights_.empty()) throw InputError("", "distribution", "needs at least one weight");
  cdf_.resize(weights_.size() + 1, 0.0);
  for (size_t i = 0; i < weights_.size(); ++i) {
    if (!(weights_[i] >= 0) || !std::isfinite(weights_[i]))
      throw InputError("", "distribution", "weight " + std::to_string(i) + " is negative or not finite");
    cdf_[i + 1] = cdf_[i] + weights_[i];
  }
  total_ = cdf_.back();
  if (total_ > 0) {
    // Equal partial sums stay exactly equal after the division (and total / total is exactly 1),
    // so zero weights, trailing ones included, keep empty intervals.
    for (double& c : cdf_) c /= total_;
  }
}

size_t Distribution1D::sample(float u, float* pmf) const {
  if (total_ <= 0) {
    if (pmf) *pmf = 0;
    return 0;
  }
  const double x = std::clamp(static_cast<double>(u), 0.0, std::nextafter(1.0, 0.0));
  // First cdf entry above x; the interval [cdf[i], cdf[i+1]) containing x is empty for zero
  // weights, so those are skipped.
  const size_t i = static_cast<size_t>(std::upper_bound(cdf_.begin(), cdf_.end(), x) - cdf_.begin()) - 1;
  if (pmf) *pmf = this->pmf(i);
  return i;
}

float Distribution1D::pmf(size_t i) const {
  return (total_ > 0 && i < weights_.size()) ? static_cast<float>(weights_[i] / total_) : 0.0f;
}

}  // namespace obscura
