#include "bake/sparse_atlas_bake.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <ctime>

#include "core/error.h"

namespace obscura {

SparseBakeResult run_sparse_atlas_bake(const Baker& baker, const BakeElements& elements, const SparseSettings& settings,
                                       uint64_t seed, uint32_t threads, BakeValues& values, Progress* progress) {
  if (elements.target != BakeTarget::Atlas) throw InputError("", "--sparse", "sparse bakes need --target atlas");
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  const std::clock_t cpu_start = std::clock();
  const size_t n = elements.elements.size();
  values.resize(n, false);
  if (progress) progress->total = n;

  // Every texel's validity first, as the dense bake finds it: texels inside geometry are no corners.
  tbb::task_arena arena(threads > 0 ? static_cast<int>(threads) : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 256), [&](const tbb::blocked_range<size_t>& r) {
      if (progress && progress->cancel.load(std::memory_order_relaxed)) return;
      for (size_t i = r.begin(); i != r.end(); ++i) {
        uint32_t probe = 0;
        values.valid[i] = elements.elements[i].usable && !baker.starts_inside(i, &probe);
        values.rays[i] = probe;
      }
      if (progress) progress->done += r.size();
    });
  });
  if (progress && progress->cancel) throw Cancelled();
  SparseBakeResult out;
  for (uint32_t r : values.rays) out.probe_rays += r;

  const uint32_t width = elements.atlas.width, height = elements.atlas.height;
  constexpr uint32_t kNoTexel = ~0u;
  std::vector<SparsePoint> points(size_t{width} * height);
  std::vector<uint32_t> element_at(points.size(), kNoTexel);
  for (size_t i = 0; i < n; ++i) {
    const LightmapTexel& t = elements.texels[i];
    const BakeElement& e = elements.elements[i];
    const size_t g = size_t{t.y} * width + t.x;
    element_at[g] = static_cast<uint32_t>(i);
    points[g] = {e.position, e.geometric_normal, e.normal, elements.atlas.triangle_chart[t.object][t.triangle],
                 values.valid[i] != 0};
  }
  const SparseEstimate estimate = [&](const uint32_t* grid_points, size_t count, SparseSample* out) {
    std::vector<uint32_t> texels(count);
    std::vector<ObscuranceEstimate> w(count);
    for (size_t k = 0; k < count; ++k) texels[k] = element_at[grid_points[k]];
    baker.estimate_points(texels.data(), count, w.data());
    for (size_t k = 0; k < count; ++k) {
      values.std_error[texels[k]] = w[k].standard_error();
      values.rays[texels[k]] += w[k].traced;
      out[k] = {w[k].w, w[k].traced, 1.0f};
    }
  };
  const SparseGridResult grid = sparse_grid(points, width, height, baker.dmax(), settings, seed, threads, estimate, progress);
  out.kind.assign(n, kSparseNone);
  for (size_t g = 0; g < points.size(); ++g) {
    if (element_at[g] == kNoTexel || grid.kind[g] == kSparseNone) continue;
    const uint32_t i = element_at[g];
    out.kind[i] = grid.kind[g];
    values.obscurance[i] = grid.w[g];
    if (grid.kind[g] == kSparseInterpolated) values.std_error[i] = Rgb(static_cast<float>(grid.stats.rmse));
  }
  for (uint32_t r : values.rays) out.run.rays += r;
  out.sparse = grid.stats;
  out.run.seconds = std::chrono::duration<double>(clock::now() - start).count();
  out.run.cpu_seconds = double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  return out;
}

}  // namespace obscura
