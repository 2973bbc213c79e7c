#include "render/sparse_obscurance.h"

namespace obscura {

std::vector<SparsePoint> sparse_points(const std::vector<PrimaryHit>& hits) {
  std::vector<SparsePoint> points(hits.size());
  for (size_t i = 0; i < hits.size(); ++i) points[i] = {hits[i].p, hits[i].ng, hits[i].ns, hits[i].object, hits[i].valid};
  return points;
}

SparseGridResult sparse_obscurance(const std::vector<PrimaryHit>& hits, uint32_t width, uint32_t height,
                                   const ObscuranceEstimator& estimator, uint32_t dim, const SparseSettings& settings,
                                   uint64_t seed, uint32_t threads, Progress* progress) {
  const SparseEstimate estimate = [&](const uint32_t* indices, size_t count, SparseSample* out) {
    for (size_t k = 0; k < count; ++k) {
      const PrimaryHit& h = hits[indices[k]];
      const ObscuranceEstimate e = estimator.estimate(h.p, h.ng, h.ns, indices[k], dim);
      out[k] = {e.w, e.traced, 1.0f};
    }
  };
  return sparse_grid(sparse_points(hits), width, height, estimator.dmax(), settings, seed, threads, estimate, progress);
}

}  // namespace obscura
