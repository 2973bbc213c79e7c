// Rays traced, by kind, for the stats line and --stats-json.
#pragma once

#include <array>
#include <cstdint>

#include <nlohmann/json.hpp>

namespace obscura {

struct RayCounts {
  uint64_t camera = 0;      // primary rays
  uint64_t shadow = 0;      // direct-light visibility
  uint64_t obscurance = 0;  // dmax-limited obscurance / AO rays
  uint64_t specular = 0;    // mirror and glass continuation rays (obscurance integrator)
  uint64_t bounce = 0;      // path-tracer continuation rays
  uint64_t reprojection = 0;  // visibility of a hit from another frame's eye (render/reprojection.h)
  uint64_t sparse_lookups = 0;  // first-hit W taken from the sparse cache (--sparse), no rays traced
  uint64_t shadow_remembered = 0;  // shadow rays a light animation answered from an earlier frame, not traced
  // Adaptive obscurances: how many estimates used k batches (k = 1 .. 63; index 64: 64 or more),
  // and the most batches any estimate used. All zero without adaptive sampling.
  static constexpr uint32_t kBatchBins = 65;
  std::array<uint64_t, kBatchBins> adaptive_batches{};
  uint32_t adaptive_max_batches = 0;
  uint64_t adaptive_batch_sum = 0;  // exact, for the mean
  void record_batches(uint32_t k) {
    adaptive_batch_sum += k;
    ++adaptive_batches[k < kBatchBins - 1 ? k : kBatchBins - 1];
    if (k > adaptive_max_batches) adaptive_max_batches = k;
  }

  uint64_t total() const { return camera + shadow + obscurance + specular + bounce + reprojection; }
  RayCounts& operator+=(const RayCounts& o) {
    camera += o.camera;
    shadow += o.shadow;
    obscurance += o.obscurance;
    specular += o.specular;
    bounce += o.bounce;
    reprojection += o.reprojection;
    sparse_lookups += o.sparse_lookups;
    shadow_remembered += o.shadow_remembered;
    for (uint32_t k = 0; k < kBatchBins; ++k) adaptive_batches[k] += o.adaptive_batches[k];
    if (o.adaptive_max_batches > adaptive_max_batches) adaptive_max_batches = o.adaptive_max_batches;
    adaptive_batch_sum += o.adaptive_batch_sum;
    return *this;
  }
  uint64_t adaptive_estimates() const {
    uint64_t n = 0;
    for (uint64_t c : adaptive_batches) n += c;
    return n;
  }
  // Rays per adaptive estimate (batches x `batch_rays`): mean, the smallest rays value at or above
  // each quantile q (10/50/90/99 %), the maximum, and the histogram as [rays, estimates] pairs
  // (the last pair, at 64 batches, counts every estimate of 64 batches or more).
  nlohmann::json adaptive_json(uint32_t batch_rays) const {
    const uint64_t n = adaptive_estimates();
    nlohmann::json hist = nlohmann::json::array();
    for (uint32_t k = 1; k < kBatchBins; ++k)
      if (adaptive_batches[k]) hist.push_back({k * batch_rays, adaptive_batches[k]});
    auto quantile = [&](double q) {
      uint64_t seen = 0;
      for (uint32_t k = 1; k < kBatchBins; ++k)
        if ((seen += adaptive_batches[k]) >= q * n) return k * batch_rays;
      return 0u;
    };
    return {{"estimates", n},
            {"batch_rays", batch_rays},
            {"mean_rays", n ? double(adaptive_batch_sum) * batch_rays / n : 0.0},
            {"p10_rays", quantile(0.10)},
            {"p50_rays", quantile(0.50)},
            {"p90_rays", quantile(0.90)},
            {"p99_rays", quantile(0.99)},
            {"max_rays", adaptive_max_batches * batch_rays},
            {"histogram", hist}};
  }
  nlohmann::json to_json() const {
    return {{"camera", camera}, {"shadow", shadow}, {"obscurance", obscurance},
            {"specular", specular}, {"bounce", bounce}, {"reprojection", reprojection}, {"total", total()},
            {"shadow_remembered", shadow_remembered}};
  }
};

}  // namespace obscura
