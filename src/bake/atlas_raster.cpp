// Conservative rasterisation of an atlas: which texels stand for which surface points. Bands of rows
// are swept top to bottom with the triangles that span them, so texels come out in row-major order
// without a per-texel buffer for the whole atlas.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "bake/lightmap_atlas.h"

namespace obscura {
namespace {

struct P2 {
  double x, y;
};
double cross(P2 a, P2 b, P2 c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }

// The texel index of coordinate v clamped to [-1, n] first, so uvs far outside the atlas stay
// integers.
int texel_floor(double v, int n) { return static_cast<int>(std::floor(std::clamp(v, -1.0, static_cast<double>(n)))); }
int texel_ceil(double v, int n) { return static_cast<int>(std::ceil(std::clamp(v, -1.0, static_cast<double>(n)))); }

// Closest point to `c` on segment a-b: the parameter along it and the squared distance.
void closest_on_segment(P2 a, P2 b, P2 c, double& t, double& d2) {
  const double ex = b.x - a.x, ey = b.y - a.y, l2 = ex * ex + ey * ey;
  t = l2 > 0 ? std::clamp(((c.x - a.x) * ex + (c.y - a.y) * ey) / l2, 0.0, 1.0) : 0.0;
  const double dx = a.x + t * ex - c.x, dy = a.y + t * ey - c.y;
  d2 = dx * dx + dy * dy;
}

// A triangle in texel coordinates (x right, y down), with the rows it overlaps.
struct RasterTriangle {
  P2 p[3];
  double area2;  // twice the signed area
  uint32_t object, triangle;
  uint64_t order;  // (object, triangle) as one number: the lower wins ties
  int y0, y1;
};

// The columns [x0, x1] whose texels in the slab [y, y + 1] overlap the triangle: the x extent of
// the triangle clipped to the slab (convex, so every column inside it overlaps).
bool row_span(const RasterTriangle& t, int y, int width, int& x0, int& x1) {
  double lo = INFINITY, hi = -INFINITY;
  const double top = y, bottom = y + 1.0;
  for (int k = 0; k < 3; ++k) {
    const P2 a = t.p[k], b = t.p[(k + 1) % 3];
    if (a.y >= top && a.y <= bottom) lo = std::min(lo, a.x), hi = std::max(hi, a.x);
    for (const double line : {top, bottom})
      if ((a.y < line) != (b.y < line) && a.y != b.y) {
        const double x = a.x + (line - a.y) / (b.y - a.y) * (b.x - a.x);
        lo = std::min(lo, x), hi = std::max(hi, x);
      }
  }
  if (!(lo < hi)) return false;
  x0 = std::max(0, texel_floor(lo, width));
  x1 = std::min(width - 1, texel_ceil(hi, width) - 1);
  return x0 <= x1;
}

struct Candidate {
  LightmapTexel texel;
  double distance2 = 0;  // 0 when the centre is covered
  uint64_t order = 0;
  int row = -1;  // the row this candidate belongs to; -1: none yet
};

// The surface point texel (x, y) takes from triangle t.
Candidate evaluate(const RasterTriangle& t, int x, int y) {
  const P2 c{x + 0.5, y + 0.5};
  double b1 = cross(t.p[0], c, t.p[2]) / t.area2;
  double b2 = cross(t.p[0], t.p[1], c) / t.area2;
  const bool covered = b1 >= 0 && b2 >= 0 && b1 + b2 <= 1;
  double d2 = 0;
  if (!covered) {
    double s, e;
    closest_on_segment(t.p[0], t.p[1], c, s, d2);
    b1 = s, b2 = 0;
    closest_on_segment(t.p[1], t.p[2], c, s, e);
    if (e < d2) d2 = e, b1 = 1 - s, b2 = s;
    closest_on_segment(t.p[2], t.p[0], c, s, e);
    if (e < d2) d2 = e, b1 = 0, b2 = 1 - s;
  }
  return {{static_cast<uint32_t>(x), static_cast<uint32_t>(y), t.object, t.triangle, static_cast<float>(b1),
           static_cast<float>(b2), covered},
          d2,
          t.order,
          y};
}

// Covering beats not covering; then the nearer; then the lower (object, triangle).
bool better(const Candidate& a, const Candidate& b) {
  if (a.texel.centre_covered != b.texel.centre_covered) return a.texel.centre_covered;
  if (!a.texel.centre_covered && a.distance2 != b.distance2) return a.distance2 < b.distance2;
  return a.order < b.order;
}

}  // namespace

std::vector<LightmapTexel> rasterize_atlas(const Scene& scene, const LightmapAtlas& atlas) {
  const int w = atlas.width, h = atlas.height;
  if (w <= 0 || h <= 0) return {};
  std::vector<RasterTriangle> tris;
  for (size_t o = 0; o < scene.objects.size() && o < atlas.corner_uvs.size(); ++o) {
    const auto& corners = atlas.corner_uvs[o];
    const size_t n = std::min(scene.objects[o].mesh.triangle_count(), corners.size() / 3);
    for (size_t t = 0; t < n; ++t) {
      RasterTriangle r;
      for (int k = 0; k < 3; ++k)
        r.p[k] = {corners[3 * t + k].x * static_cast<double>(w), (1 - corners[3 * t + k].y) * static_cast<double>(h)};
      r.area2 = cross(r.p[0], r.p[1], r.p[2]);
      if (!(std::fabs(r.area2) > 1e-12) || !std::isfinite(r.area2)) continue;
      const double y_lo = std::min({r.p[0].y, r.p[1].y, r.p[2].y}), y_hi = std::max({r.p[0].y, r.p[1].y, r.p[2].y});
      r.y0 = std::max(0, texel_floor(y_lo, h));
      r.y1 = std::min(h - 1, texel_ceil(y_hi, h) - 1);
      if (r.y0 > r.y1) continue;
      r.object = static_cast<uint32_t>(o);
      r.triangle = static_cast<uint32_t>(t);
      r.order = static_cast<uint64_t>(o) << 32 | t;
      tris.push_back(r);
    }
  }
  // Triangles by their first row (a counting sort).
  std::vector<uint32_t> first(static_cast<size_t>(h) + 1, 0), by_row(tris.size());
  for (const RasterTriangle& t : tris) ++first[t.y0 + 1];
  for (int y = 0; y < h; ++y) first[y + 1] += first[y];
  {
    std::vector<uint32_t> fill(first.begin(), first.end() - 1);
    for (uint32_t i = 0; i < tris.size(); ++i) by_row[fill[tris[i].y0]++] = i;
  }
  // Bands of rows in parallel, each sweeping its rows with the triangles that reach into it, joined
  // in row order: the same texels on any number of threads.
  constexpr int kBand = 32;
  const int bands = (h + kBand - 1) / kBand;
  std::vector<std::vector<uint32_t>> carried(bands);  // triangles starting above the band
  for (uint32_t i = 0; i < tris.size(); ++i)
    for (int band = tris[i].y0 / kBand + 1; band <= tris[i].y1 / kBand; ++band) carried[band].push_back(i);
  std::vector<std::vector<LightmapTexel>> out(bands);
  tbb::parallel_for(tbb::blocked_range<int>(0, bands, 1), [&](const tbb::blocked_range<int>& range) {
    std::vector<Candidate> row(w);
    for (int band = range.begin(); band != range.end(); ++band) {
      std::vector<uint32_t> active = std::move(carried[band]);
      std::vector<LightmapTexel>& texels = out[band];
      for (int y = band * kBand; y < std::min(h, (band + 1) * kBand); ++y) {
        active.insert(active.end(), by_row.begin() + first[y], by_row.begin() + first[y + 1]);
        int row_lo = w, row_hi = -1;
        for (uint32_t i : active) {
          const RasterTriangle& t = tris[i];
          int x0, x1;
          if (!row_span(t, y, w, x0, x1)) continue;
          row_lo = std::min(row_lo, x0), row_hi = std::max(row_hi, x1);
          for (int x = x0; x <= x1; ++x) {
            Candidate& best = row[x];
            if (best.row == y && best.texel.centre_covered && best.order < t.order) continue;
            const Candidate next = evaluate(t, x, y);
            if (best.row != y || better(next, best)) best = next;
          }
        }
        for (int x = row_lo; x <= row_hi; ++x)
          if (row[x].row == y) texels.push_back(row[x].texel);
        active.erase(std::remove_if(active.begin(), active.end(), [&](uint32_t i) { return tris[i].y1 <= y; }),
                     active.end());
      }
    }
  });
  size_t total = 0;
  for (const auto& band : out) total += band.size();
  std::vector<LightmapTexel> texels;
  texels.reserve(total);
  for (auto& band : out) {
    texels.insert(texels.end(), band.begin(), band.end());
    std::vector<LightmapTexel>().swap(band);
  }
  return texels;
}

}  // namespace obscura
