// Discrete distribution over indices with probability proportional to non-negative weights
// (light selection by power, texel or triangle choice by area).
#pragma once

#include <cstddef>
#include <vector>

namespace obscura {

class Distribution1D {
 public:
  // Throws InputError when `weights` is empty or holds a negative or non-finite weight. All-zero
  // weights are allowed: then total() is 0 and every pmf is 0 (callers check total() first).
  explicit Distribution1D(std::vector<double> weights);

  // Index for u in [0,1) (clamped into it) by inverting the cumulative sum; zero-weight indices
  // are never returned unless every weight is zero. Writes the index's probability to *pmf when
  // pmf is not null.
  size_t sample(float u, float* pmf) const;
  float pmf(size_t i) const;
  size_t size() const { return weights_.size(); }
  double total() const { return total_; }

 private:
  std::vector<double> weights_;
  std::vector<double> cdf_;  // size() + 1 entries, cdf_[0] = 0, cdf_.back() = 1 exactly
  double total_ = 0;
};

}  // namespace obscura
