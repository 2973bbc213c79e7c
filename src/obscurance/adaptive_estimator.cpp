#include "obscurance/adaptive_estimator.h"

#include <algorithm>
#include <cmath>

#include "sampling/hash.h"

namespace obscura {

ObscuranceEstimate AdaptiveObscuranceEstimator::estimate(Vec3 p, Vec3 ng, Vec3 ns, uint64_t element, uint32_t dimension,
                                                         float target_error, uint32_t max_rays) const {
  const uint32_t batch = batch_.rays_per_estimate();
  double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
  uint64_t n = 0;
  uint32_t traced = 0;
  const double target2 = double(target_error) * target_error;
  for (uint32_t b = 0;; ++b) {
    const uint64_t key = b == 0 ? element : hash_combine(element, b);
    const ObscuranceEstimate e = batch_.estimate(p, ng, ns, key, dimension);
    // Back from (mean, sample variance) to sums: sum = m k, sum2 = v (k - 1) + m^2 k.
    for (int c = 0; c < 3; ++c) {
      const double m = e.w[c], v = e.variance[c];
      sum[c] += m * e.rays;
      sum2[c] += v * (e.rays - 1.0) + m * m * e.rays;
    }
    n += e.rays;
    traced += e.traced;
    if (n + batch > max_rays) break;
    if (b + 1 < kMinBatches) continue;
    bool below = true;
    for (int c = 0; c < 3 && below; ++c) {
      const double mean = sum[c] / n;
      const double var = std::max(0.0, sum2[c] - n * mean * mean) / (n - 1);
      below = var / n < target2;
    }
    if (below) break;
  }
  return ObscuranceEstimate::from_sums(sum, sum2, static_cast<uint32_t>(n), traced);
}

}  // namespace obscura
