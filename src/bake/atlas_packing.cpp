// Packing a generated atlas: charts' boxes on shelves, tallest first, and the searches over density
// or atlas size that make them fit.
#include <algorithm>
#include <climits>
#include <cmath>
#include <numeric>
#include <string>

#include "bake/atlas_charts.h"
#include "core/error.h"

namespace obscura::atlas {

int chart_box_size(float extent, float texels_per_unit) {
  const double texels = static_cast<double>(extent) * texels_per_unit;
  if (!(texels < 1e8)) return INT_MAX / 4;
  // floor + 1: the chart, centred, never reaches the box's edges, so conservative rasterisation
  // stays inside the box.
  return static_cast<int>(std::floor(texels)) + 1;
}

std::vector<uint32_t> packing_order(const std::vector<Chart>& charts) {
  std::vector<uint32_t> order(charts.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    if (charts[a].height != charts[b].height) return charts[a].height > charts[b].height;
    return charts[a].width > charts[b].width;
  });
  return order;
}

namespace {

// The shelves' free widths in a max segment tree, to find the first shelf with room in O(log n).
class ShelfTree {
 public:
  explicit ShelfTree(int64_t capacity) {
    while (static_cast<int64_t>(leaves_) < capacity) leaves_ *= 2;
    free_.assign(2 * leaves_, -1);
  }
  // The first shelf with at least `need` free texels, or -1.
  int64_t first_with(int64_t need) const {
    if (free_[1] < need) return -1;
    size_t i = 1;
    while (i < leaves_) i = free_[2 * i] >= need ? 2 * i : 2 * i + 1;
    return static_cast<int64_t>(i - leaves_);
  }
  void set(int64_t shelf, int64_t free) {
    size_t i = leaves_ + shelf;
    free_[i] = free;
    for (i /= 2; i >= 1; i /= 2) free_[i] = std::max(free_[2 * i], free_[2 * i + 1]);
  }

 private:
  size_t leaves_ = 1;
  std::vector<int64_t> free_;
};

}  // namespace

// First-fit decreasing height: boxes, tallest first, go on the first shelf with room for them (every
// open shelf is at least as tall), else on a new shelf below the last.
bool pack_charts(const std::vector<Chart>& charts, const std::vector<uint32_t>& order, float texels_per_unit,
                 int resolution, int padding, std::vector<ChartPlacement>& placements) {
  placements.resize(charts.size());
  const int64_t r = resolution, p = padding;
  ShelfTree tree(r / (1 + p) + 1);
  std::vector<int64_t> shelf_y, shelf_x;
  int64_t next_y = p;  // where a new shelf would start
  for (uint32_t i : order) {
    const int64_t w = chart_box_size(charts[i].width, texels_per_unit);
    const int64_t h = chart_box_size(charts[i].height, texels_per_unit);
    if (w + 2 * p > r || h + 2 * p > r) return false;
    int64_t shelf = tree.first_with(w + p);
    if (shelf < 0) {
      if (next_y + h + p > r) return false;
      shelf = static_cast<int64_t>(shelf_y.size());
      shelf_y.push_back(next_y);
      shelf_x.push_back(p);
      next_y += h + p;
    }
    placements[i] = {static_cast<int>(shelf_x[shelf]), static_cast<int>(shelf_y[shelf]), static_cast<int>(w),
                     static_cast<int>(h)};
    shelf_x[shelf] += w + p;
    tree.set(shelf, r - shelf_x[shelf]);
  }
  return true;
}

float fit_density(const std::vector<Chart>& charts, int resolution, int padding, const std::string& source,
                  std::vector<ChartPlacement>& placements) {
  const std::vector<uint32_t> order = packing_order(charts);
  if (!pack_charts(charts, order, 0, resolution, padding, placements))
    throw InputError(source, "--resolution",
                     std::to_string(charts.size()) + " charts do not fit in " + std::to_string(resolution) +
                         "^2 texels with padding " + std::to_string(padding) + "; raise the resolution");
  // Above `hi` the boxes alone would cover more than the atlas.
  double area = 0, widest = 0;
  for (const Chart& c : charts)
    area += static_cast<double>(c.width) * c.height, widest = std::max<double>(widest, c.width);
  double lo = 0, hi = resolution / std::max(std::sqrt(area), 1e-30);
  if (widest > 0) hi = std::min(hi, resolution / widest);
  hi *= 1.0001;
  if (pack_charts(charts, order, static_cast<float>(hi), resolution, padding, placements)) lo = hi;
  for (int i = 0; i < 48 && hi - lo > 1e-6 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (pack_charts(charts, order, static_cast<float>(mid), resolution, padding, placements) ? lo : hi) = mid;
  }
  pack_charts(charts, order, static_cast<float>(lo), resolution, padding, placements);
  return static_cast<float>(lo);
}

int fit_resolution(const std::vector<Chart>& charts, float texels_per_unit, int padding, const std::string& source,
                   std::vector<ChartPlacement>& placements) {
  const std::vector<uint32_t> order = packing_order(charts);
  // Lower bound: the padded boxes' area, and the largest box.
  double area = 0;
  int64_t largest = 0;
  for (const Chart& c : charts) {
    const int64_t w = chart_box_size(c.width, texels_per_unit), h = chart_box_size(c.height, texels_per_unit);
    area += static_cast<double>(w + padding) * (h + padding);
    largest = std::max({largest, w, h});
  }
  const double bound = std::max(std::ceil(std::sqrt(area)) + padding, static_cast<double>(largest + 2 * padding));
  const auto fits = [&](int r) { return pack_charts(charts, order, texels_per_unit, r, padding, placements); };
  const auto too_large = [&] {
    return InputError(source, "--texels-per-unit",
                      "the atlas would exceed " + std::to_string(kMaxResolution) + "^2 texels; lower the density");
  };
  if (bound > kMaxResolution) throw too_large();
  int fail = std::max(static_cast<int>(bound) - 1, 0), fit = static_cast<int>(bound);
  while (!fits(fit)) {
    if (fit == kMaxResolution) throw too_large();
    fail = fit;
    fit = std::min(kMaxResolution, fit + std::max(1, fit / 16));
  }
  while (fit - fail > 1) {
    const int mid = fail + (fit - fail) / 2;
    (fits(mid) ? fit : fail) = mid;
  }
  fits(fit);
  return fit;
}

}  // namespace obscura::atlas
