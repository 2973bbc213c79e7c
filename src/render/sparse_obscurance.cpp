#include "render/sparse_obscurance.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "sampling/hash.h"

namespace obscura {

namespace {

enum Kind : uint8_t { kNoHit = 0, kEstimated = 1, kInterpolated = 2, kValidation = 3 };

struct Cell {
  uint32_t x0, y0, x1, y1;  // inclusive corners, x0 < x1 or the cell is one column (likewise y)
};

class Sparse {
 public:
  Sparse(const std::vector<PrimaryHit>& hits, uint32_t width, uint32_t height, const ObscuranceEstimator& estimator,
         uint32_t dim, const SparseSettings& s, Progress* progress)
      : hits_(hits), width_(width), height_(height), estimator_(estimator), dim_(dim), s_(s), progress_(progress),
        arena_(s.threads > 0 ? static_cast<int>(s.threads) : tbb::task_arena::automatic) {
    result_.w.assign(hits.size(), Rgb(0.0f));
    result_.kind.assign(hits.size(), kNoHit);
    done_.assign(hits.size(), 0);
  }

  SparseResult run() {
    std::vector<Cell> cells;
    for (uint32_t y = 0; y + 1 < std::max(height_, 2u); y += s_.spacing)
      for (uint32_t x = 0; x + 1 < std::max(width_, 2u); x += s_.spacing)
        cells.push_back({x, y, std::min(x + s_.spacing, width_ - 1), std::min(y + s_.spacing, height_ - 1)});
    std::vector<Cell> leaves;
    while (!cells.empty()) {
      std::vector<uint32_t> needed;
      for (const Cell& c : cells)
        for (uint32_t i : corners(c))
          if (!done_[i] && hits_[i].valid) done_[i] = 1, needed.push_back(i);
      estimate(needed, kEstimated);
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
    for (const Cell& c : leaves) interpolate(c);
    validate();
    for (uint8_t k : result_.kind) result_.estimated += k == kEstimated, result_.interpolated += k == kInterpolated;
    return std::move(result_);
  }

 private:
  size_t at(uint32_t x, uint32_t y) const { return size_t{y} * width_ + x; }
  std::array<uint32_t, 4> corners(const Cell& c) const {
    return {uint32_t(at(c.x0, c.y0)), uint32_t(at(c.x1, c.y0)), uint32_t(at(c.x0, c.y1)), uint32_t(at(c.x1, c.y1))};
  }

  // The geometric error measure, plus the corners' W (see the header).
  bool smooth(const Cell& c) const {
    const auto k = corners(c);
    const float reach = s_.distance_tolerance * estimator_.dmax();
    for (uint32_t a = 0; a < 4; ++a) {
      if (!hits_[k[a]].valid) return false;
      for (uint32_t b = a + 1; b < 4; ++b) {
        const PrimaryHit &p = hits_[k[a]], &q = hits_[k[b]];
        if (1 - dot(p.ns, q.ns) > s_.normal_tolerance || 1 - dot(p.ng, q.ng) > s_.normal_tolerance) return false;
        if (length(p.p - q.p) > reach) return false;
        const Rgb d = result_.w[k[a]] - result_.w[k[b]];
        if (std::max({std::fabs(d.r), std::fabs(d.g), std::fabs(d.b)}) > s_.value_tolerance) return false;
      }
    }
    return true;
  }

  void interpolate(const Cell& c) {
    const auto k = corners(c);
    const float sx = c.x1 > c.x0 ? 1.0f / (c.x1 - c.x0) : 0.0f, sy = c.y1 > c.y0 ? 1.0f / (c.y1 - c.y0) : 0.0f;
    for (uint32_t y = c.y0; y <= c.y1; ++y)
      for (uint32_t x = c.x0; x <= c.x1; ++x) {
        const size_t i = at(x, y);
        if (done_[i] || !hits_[i].valid) continue;
        const float tx = (x - c.x0) * sx, ty = (y - c.y0) * sy;
        result_.w[i] = (result_.w[k[0]] * (1 - tx) + result_.w[k[1]] * tx) * (1 - ty) +
                       (result_.w[k[2]] * (1 - tx) + result_.w[k[3]] * tx) * ty;
        result_.kind[i] = kInterpolated;
      }
  }

  // Estimates W at `pixels` in parallel (each a pure function of its element), marking them `kind`.
  void estimate(const std::vector<uint32_t>& pixels, Kind kind) {
    std::atomic<uint64_t> rays{0};
    arena_.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, pixels.size(), 64), [&](const tbb::blocked_range<size_t>& r) {
        if (progress_ && progress_->cancel.load(std::memory_order_relaxed)) return;
        uint64_t local = 0;
        for (size_t j = r.begin(); j != r.end(); ++j) {
          const uint32_t i = pixels[j];
          const PrimaryHit& h = hits_[i];
          const ObscuranceEstimate e = estimator_.estimate(h.p, h.ng, h.ns, i, dim_);
          result_.w[i] = e.w;
          result_.kind[i] = kind;
          local += e.traced;
        }
        rays += local;
        if (progress_) progress_->done += r.size(), progress_->rays += local;
      });
    });
    if (progress_ && progress_->cancel) throw Cancelled();
    result_.rays += rays;
  }

  // A seeded random sample of the interpolated pixels, estimated: the interpolation error measured.
  void validate() {
    std::vector<std::pair<uint64_t, uint32_t>> order;
    for (uint32_t i = 0; i < result_.kind.size(); ++i)
      if (result_.kind[i] == kInterpolated) order.push_back({hash_combine(s_.seed, i), i});
    const size_t k = std::min<size_t>(s_.validation, order.size());
    std::partial_sort(order.begin(), order.begin() + k, order.end());
    std::vector<uint32_t> pixels;
    std::vector<Rgb> interpolated;
    for (size_t j = 0; j < k; ++j) pixels.push_back(order[j].second), interpolated.push_back(result_.w[order[j].second]);
    estimate(pixels, kValidation);
    result_.validation = static_cast<uint32_t>(k);
    if (k < 2) return;
    double sum = 0, sum2 = 0;
    for (size_t j = 0; j < k; ++j) {
      const Rgb d = interpolated[j] - result_.w[pixels[j]];
      const double e2 = (double(d.r) * d.r + double(d.g) * d.g + double(d.b) * d.b) / 3;
      sum += e2;
      sum2 += e2 * e2;
    }
    const double mse = sum / k, var = std::max(0.0, sum2 / k - mse * mse) * k / (k - 1);
    result_.rmse = std::sqrt(mse);
    // Delta method: se(sqrt(m)) = se(m) / (2 sqrt(m)).
    result_.rmse_stderr = mse > 0 ? std::sqrt(var / k) / (2 * result_.rmse) : 0.0;
  }

  const std::vector<PrimaryHit>& hits_;
  uint32_t width_, height_;
  const ObscuranceEstimator& estimator_;
  uint32_t dim_;
  SparseSettings s_;
  Progress* progress_;
  tbb::task_arena arena_;
  SparseResult result_;
  std::vector<uint8_t> done_;  // W estimated (or scheduled) at this pixel
};

}  // namespace

SparseResult sparse_obscurance(const std::vector<PrimaryHit>& hits, uint32_t width, uint32_t height,
                               const ObscuranceEstimator& estimator, uint32_t dim, const SparseSettings& settings,
                               Progress* progress) {
  if (settings.spacing == 0 || (settings.spacing & (settings.spacing - 1)) != 0 || settings.spacing > 1024)
    throw InputError("", "spacing", "must be a power of two up to 1024");
  if (hits.size() != size_t{width} * height) throw InputError("", "hits", "one primary hit per pixel expected");
  if (progress) progress->total = hits.size();
  return Sparse(hits, width, height, estimator, dim, settings, progress).run();
}

}  // namespace obscura
