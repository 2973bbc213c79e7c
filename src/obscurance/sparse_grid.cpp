#include "obscurance/sparse_grid.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>

#include "core/error.h"
#include "core/json_keys.h"
#include "sampling/hash.h"

namespace obscura {

void read_settings(const nlohmann::json& j, const std::string& path, const std::string& file, SparseSettings& s) {
  check_known_keys(j, path, {"spacing", "normal_tolerance", "distance_tolerance", "value_tolerance", "validation"}, file);
  try {
    if (j.contains("spacing")) s.spacing = j.at("spacing").get<uint32_t>();
    if (j.contains("normal_tolerance")) s.normal_tolerance = j.at("normal_tolerance").get<float>();
    if (j.contains("distance_tolerance")) s.distance_tolerance = j.at("distance_tolerance").get<float>();
    if (j.contains("value_tolerance")) s.value_tolerance = j.at("value_tolerance").get<float>();
    if (j.contains("validation")) s.validation = j.at("validation").get<uint32_t>();
  } catch (const nlohmann::json::exception&) {
    throw InputError(file, "key " + path, "wrong type in the sparse settings");
  }
}

nlohmann::json to_json(const SparseSettings& s) {
  return {{"spacing", s.spacing},
          {"normal_tolerance", s.normal_tolerance},
          {"distance_tolerance", s.distance_tolerance},
          {"value_tolerance", s.value_tolerance},
          {"validation", s.validation}};
}

void validate(const SparseSettings& s, const SettingOrigin& origin) {
  if (s.spacing == 0 || (s.spacing & (s.spacing - 1)) != 0 || s.spacing > 1024)
    throw origin.error("spacing", "spacing", "must be a power of two up to 1024");
  if (!(s.normal_tolerance >= 0 && s.normal_tolerance <= 2))
    throw origin.error("normal_tolerance", "normal-tolerance", "must be in [0, 2] (1 - cos of the largest angle)");
  if (!(s.distance_tolerance >= 0) || !std::isfinite(s.distance_tolerance))
    throw origin.error("distance_tolerance", "distance-tolerance", "must be a number >= 0 (a fraction of dmax)");
  if (!(s.value_tolerance >= 0) || !std::isfinite(s.value_tolerance))
    throw origin.error("value_tolerance", "value-tolerance", "must be a number >= 0");
}

nlohmann::json SparseStats::to_json() const {
  return {{"points", points},
          {"estimated", estimated},
          {"interpolated", interpolated},
          {"validation", validation},
          {"rays", rays},
          {"rmse", rmse},
          {"rmse_stderr", rmse_stderr}};
}

bool sparse_compatible(const SparsePoint& a, const SparsePoint& b, const SparseSettings& s, float dmax) {
  if (!a.valid || !b.valid || a.group != b.group) return false;
  if (1 - dot(a.ns, b.ns) > s.normal_tolerance || 1 - dot(a.ng, b.ng) > s.normal_tolerance) return false;
  return length(a.p - b.p) <= s.distance_tolerance * dmax;
}

namespace {

struct Cell {
  uint32_t x0, y0, x1, y1;  // inclusive corners, x0 < x1 or the cell is one column (likewise y)
};

class Grid {
 public:
  Grid(const std::vector<SparsePoint>& points, uint32_t width, uint32_t height, float dmax, const SparseSettings& s,
       uint64_t seed, uint32_t threads, const SparseEstimate& estimate, Progress* progress)
      : points_(points), width_(width), height_(height), dmax_(dmax), s_(s), seed_(seed), estimate_(estimate),
        progress_(progress), arena_(threads > 0 ? static_cast<int>(threads) : tbb::task_arena::automatic) {
    result_.w.assign(points.size(), Rgb(0.0f));
    result_.kind.assign(points.size(), kSparseNone);
    result_.weight.assign(points.size(), 0.0f);
    done_.assign(points.size(), 0);
  }

  SparseGridResult run() {
    std::vector<Cell> cells;
    for (uint32_t y = 0; y + 1 < std::max(height_, 2u); y += s_.spacing)
      for (uint32_t x = 0; x + 1 < std::max(width_, 2u); x += s_.spacing)
        cells.push_back({x, y, std::min(x + s_.spacing, width_ - 1), std::min(y + s_.spacing, height_ - 1)});
    std::vector<Cell> leaves;
    while (!cells.empty()) {
      std::vector<uint32_t> needed;
      for (const Cell& c : cells)
        for (uint32_t i : corners(c))
          if (!done_[i] && points_[i].valid) done_[i] = 1, needed.push_back(i);
      estimate(needed, kSparseEstimated);
      std::vector<Cell> next;
      for (const Cell& c : cells) {
        if (smooth(c)) {
          leaves.push_back(c);
        } else if (c.x1 - c.x0 > 1 || c.y1 - c.y0 > 1) {
          const uint32_t xm = (c.x0 + c.x1) / 2, ym = (c.y0 + c.y1) / 2;
          for (const Cell& q : {Cell{c.x0, c.y0, xm, ym}, Cell{xm, c.y0, c.x1, ym}, Cell{c.x0, ym, xm, c.y1},
                                Cell{xm, ym, c.x1, c.y1}})
            if (q.x1 > q.x0 || q.y1 > q.y0) next.push_back(q);
        }
      }
      cells = std::move(next);
    }
    std::vector<uint32_t> strays;
    for (const Cell& c : leaves) interpolate(c, strays);
    estimate(strays, kSparseEstimated);
    validate();
    SparseStats& st = result_.stats;
    for (size_t i = 0; i < points_.size(); ++i) {
      st.points += points_[i].valid;
      st.estimated += result_.kind[i] == kSparseEstimated;
      st.interpolated += result_.kind[i] == kSparseInterpolated;
    }
    return std::move(result_);
  }

 private:
  size_t at(uint32_t x, uint32_t y) const { return size_t{y} * width_ + x; }
  std::array<uint32_t, 4> corners(const Cell& c) const {
    return {uint32_t(at(c.x0, c.y0)), uint32_t(at(c.x1, c.y0)), uint32_t(at(c.x0, c.y1)), uint32_t(at(c.x1, c.y1))};
  }
  bool has_value(uint32_t i) const { return points_[i].valid && result_.weight[i] > 0; }

  // The error measure of the header: geometry, plus the corners' W.
  bool smooth(const Cell& c) const {
    const auto k = corners(c);
    for (uint32_t a = 0; a < 4; ++a) {
      if (!has_value(k[a])) return false;
      for (uint32_t b = a + 1; b < 4; ++b) {
        if (!sparse_compatible(points_[k[a]], points_[k[b]], s_, dmax_)) return false;
        const Rgb d = result_.w[k[a]] - result_.w[k[b]];
        if (std::max({std::fabs(d.r), std::fabs(d.g), std::fabs(d.b)}) > s_.value_tolerance) return false;
      }
    }
    return true;
  }

  void interpolate(const Cell& c, std::vector<uint32_t>& strays) {
    const auto k = corners(c);
    const float sx = c.x1 > c.x0 ? 1.0f / (c.x1 - c.x0) : 0.0f, sy = c.y1 > c.y0 ? 1.0f / (c.y1 - c.y0) : 0.0f;
    for (uint32_t y = c.y0; y <= c.y1; ++y)
      for (uint32_t x = c.x0; x <= c.x1; ++x) {
        const size_t i = at(x, y);
        if (done_[i] || !points_[i].valid) continue;
        done_[i] = 1;
        bool fits = true;
        for (uint32_t corner : k) fits = fits && sparse_compatible(points_[i], points_[corner], s_, dmax_);
        if (!fits) {
          strays.push_back(static_cast<uint32_t>(i));
          continue;
        }
        const float tx = (x - c.x0) * sx, ty = (y - c.y0) * sy;
        result_.w[i] = (result_.w[k[0]] * (1 - tx) + result_.w[k[1]] * tx) * (1 - ty) +
                       (result_.w[k[2]] * (1 - tx) + result_.w[k[3]] * tx) * ty;
        result_.kind[i] = kSparseInterpolated;
      }
  }

  // Estimates W at `indices` in parallel (each a pure function of its index), marking them `kind`.
  // Batches of kBatch consecutive indices, fixed whatever the threads: a batch's rays go out as
  // one stream, and the results must not depend on how the work was grouped.
  void estimate(const std::vector<uint32_t>& indices, SparseKind kind) {
    constexpr size_t kBatch = 64;
    const size_t batches = (indices.size() + kBatch - 1) / kBatch;
    std::atomic<uint64_t> rays{0};
    arena_.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, batches, 1), [&](const tbb::blocked_range<size_t>& r) {
        std::vector<SparseSample> out(kBatch);
        for (size_t b = r.begin(); b != r.end(); ++b) {
          if (progress_ && progress_->cancel.load(std::memory_order_relaxed)) return;
          const size_t first = b * kBatch, count = std::min(kBatch, indices.size() - first);
          estimate_(indices.data() + first, count, out.data());
          uint64_t local = 0;
          for (size_t j = 0; j < count; ++j) {
            const uint32_t i = indices[first + j];
            result_.w[i] = out[j].w;
            result_.weight[i] = out[j].weight;
            result_.kind[i] = kind;
            local += out[j].rays;
          }
          rays += local;
          if (progress_) progress_->done += count, progress_->rays += local;
        }
      });
    });
    if (progress_ && progress_->cancel) throw Cancelled();
    result_.stats.rays += rays;
  }

  // A seeded random sample of the interpolated points, estimated: the interpolation error measured.
  void validate() {
    std::vector<std::pair<uint64_t, uint32_t>> order;
    for (uint32_t i = 0; i < result_.kind.size(); ++i)
      if (result_.kind[i] == kSparseInterpolated) order.push_back({hash_combine(seed_, i), i});
    const size_t k = std::min<size_t>(s_.validation, order.size());
    std::partial_sort(order.begin(), order.begin() + k, order.end());
    std::vector<uint32_t> sample;
    std::vector<Rgb> interpolated;
    for (size_t j = 0; j < k; ++j) sample.push_back(order[j].second), interpolated.push_back(result_.w[order[j].second]);
    estimate(sample, kSparseValidation);
    result_.stats.validation = static_cast<uint32_t>(k);
    if (k < 2) return;
    double sum = 0, sum2 = 0;
    for (size_t j = 0; j < k; ++j) {
      const float weight = result_.weight[sample[j]];
      const Rgb d = (interpolated[j] - result_.w[sample[j]]) * weight;
      const double e2 = (double(d.r) * d.r + double(d.g) * d.g + double(d.b) * d.b) / 3;
      sum += e2;
      sum2 += e2 * e2;
    }
    const double mse = sum / k, var = std::max(0.0, sum2 / k - mse * mse) * k / (k - 1);
    result_.stats.rmse = std::sqrt(mse);
    // Delta method: se(sqrt(m)) = se(m) / (2 sqrt(m)).
    result_.stats.rmse_stderr = mse > 0 ? std::sqrt(var / k) / (2 * result_.stats.rmse) : 0.0;
  }

  const std::vector<SparsePoint>& points_;
  uint32_t width_, height_;
  float dmax_;
  SparseSettings s_;
  uint64_t seed_;
  const SparseEstimate& estimate_;
  Progress* progress_;
  tbb::task_arena arena_;
  SparseGridResult result_;
  std::vector<uint8_t> done_;  // estimated, scheduled or interpolated
};

}  // namespace

SparseGridResult sparse_grid(const std::vector<SparsePoint>& points, uint32_t width, uint32_t height, float dmax,
                             const SparseSettings& settings, uint64_t seed, uint32_t threads,
                             const SparseEstimate& estimate, Progress* progress) {
  validate(settings);
  if (points.size() != size_t{width} * height) throw InputError("", "points", "one grid point per cell expected");
  if (progress) progress->total = points.size();
  return Grid(points, width, height, dmax, settings, seed, threads, estimate, progress).run();
}

}  // namespace obscura
