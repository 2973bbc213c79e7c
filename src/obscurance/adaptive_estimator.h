// Adaptive obscurance sampling (dissertation 8.3.1): rays are cast in batches at one point, and
// sampling stops once the estimated standard error of W falls below a target, or at a maximum
// number of rays. Shared by every caller that estimates W per element (render, bake).
//
// Each batch is one full point set of the wrapped estimator's sampler (rays_per_estimate() rays),
// drawn for its own element key: batch 0 uses `element` itself (so a first batch is exactly the
// fixed-sampling estimate), batch b > 0 uses hash_combine(element, b). Batches are therefore
// deterministic, distinct and independent, and the result is a pure function of the arguments.
//
// The standard error is the per-ray sample variance over all rays so far divided by their number,
// in the worst RGB channel. It is exact for independent (random) rays and an overestimate for
// stratified and low-discrepancy sets, which then stop later than they need to, never earlier.
// At least kMinBatches batches are cast, so a few rays that happen to agree do not stop sampling
// on a variance of zero.
#pragma once

#include <cstdint>

#include "obscurance/estimator.h"

namespace obscura {

class AdaptiveObscuranceEstimator {
 public:
  static constexpr uint32_t kMinBatches = 2;

  // `batch` must outlive this object; its sampler's count is the batch size.
  explicit AdaptiveObscuranceEstimator(const ObscuranceEstimator& batch) : batch_(batch) {}

  // W at p (as ObscuranceEstimator::estimate), stopping when standard_error() < target_error in
  // every channel after at least kMinBatches batches, or when another batch would exceed
  // max_rays (at least one batch is always cast). The estimate's rays field is the rays used.
  ObscuranceEstimate estimate(Vec3 p, Vec3 ng, Vec3 ns, uint64_t element, uint32_t dimension, float target_error,
                              uint32_t max_rays) const;

  uint32_t batch_rays() const { return batch_.rays_per_estimate(); }

 private:
  const ObscuranceEstimator& batch_;
};

}  // namespace obscura
