// Conservative rasterisation of an atlas: which texels stand for which surface points.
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

// Closest point to `c` on segment a-b: the parameter along it and the squared distance.
void closest_on_segment(P2 a, P2 b, P2 c, double& t, double& d2) {
  const double ex = b.x - a.x, ey = b.y - a.y, l2 = ex * ex + ey * ey;
  t = l2 > 0 ? std::clamp(((c.x - a.x) * ex + (c.y - a.y) * ey) / l2, 0.0, 1.0) : 0.0;
  const double dx = a.x + t * ex - c.x, dy = a.y + t * ey - c.y;
  d2 = dx * dx + dy * dy;
}

struct Candidate {
  LightmapTexel texel;
  double distance2 = 0;  // 0 when the centre is covered
};

}  // namespace

std::vector<LightmapTexel> rasterize_atlas(const Scene& scene, const LightmapAtlas& atlas) {
  const int w = atlas.width, h = atlas.height;
  if (w <= 0 || h <= 0) return {};
  std::vector<uint32_t> slot(static_cast<size_t>(w) * h, UINT32_MAX);
  std::vector<Candidate> candidates;
  for (size_t o = 0; o < scene.objects.size() && o < atlas.corner_uvs.size(); ++o) {
    const auto& corners = atlas.corner_uvs[o];
    const size_t triangles = std::min(scene.objects[o].mesh.triangle_count(), corners.size() / 3);
    for (size_t t = 0; t < triangles; ++t) {
      P2 p[3];
      for (int k = 0; k < 3; ++k) p[k] = {corners[3 * t + k].x * static_cast<double>(w), (1 - corners[3 * t + k].y) * static_cast<double>(h)};
      const double area2 = cross(p[0], p[1], p[2]);
      if (!(std::fabs(area2) > 1e-12) || !std::isfinite(area2)) continue;
      const double sign = area2 > 0 ? 1 : -1;
      const double x_lo = std::min({p[0].x, p[1].x, p[2].x}), x_hi = std::max({p[0].x, p[1].x, p[2].x});
      const double y_lo = std::min({p[0].y, p[1].y, p[2].y}), y_hi = std::max({p[0].y, p[1].y, p[2].y});
      const int x0 = std::max(0, static_cast<int>(std::floor(x_lo))), x1 = std::min(w - 1, static_cast<int>(std::ceil(x_hi)) - 1);
      const int y0 = std::max(0, static_cast<int>(std::floor(y_lo))), y1 = std::min(h - 1, static_cast<int>(std::ceil(y_hi)) - 1);
      // Edge k's function sign * cross(p[k], p[k+1], q) = a q.x + b q.y + c is positive inside.
      double ea[3], eb[3], ec[3];
      for (int k = 0; k < 3; ++k) {
        const P2 a = p[k], b = p[(k + 1) % 3];
        ea[k] = -sign * (b.y - a.y);
        eb[k] = sign * (b.x - a.x);
        ec[k] = -(ea[k] * a.x + eb[k] * a.y);
      }
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          bool touches = true;
          for (int k = 0; k < 3 && touches; ++k) {
            // The edge function's largest value over the texel's square, at the corner it points to.
            const double qx = x + (ea[k] > 0 ? 1 : 0), qy = y + (eb[k] > 0 ? 1 : 0);
            touches = ea[k] * qx + eb[k] * qy + ec[k] > 0;
          }
          if (!touches) continue;
          const P2 c{x + 0.5, y + 0.5};
          double b1 = cross(p[0], c, p[2]) / cross(p[0], p[1], p[2]);
          double b2 = cross(p[0], p[1], c) / cross(p[0], p[1], p[2]);
          const bool covered = b1 >= 0 && b2 >= 0 && b1 + b2 <= 1;
          double d2 = 0;
          if (!covered) {
            double s, e;
            closest_on_segment(p[0], p[1], c, s, d2);
            b1 = s, b2 = 0;
            closest_on_segment(p[1], p[2], c, s, e);
            if (e < d2) d2 = e, b1 = 1 - s, b2 = s;
            closest_on_segment(p[2], p[0], c, s, e);
            if (e < d2) d2 = e, b1 = 0, b2 = 1 - s;
          }
          const size_t i = static_cast<size_t>(y) * w + x;
          const Candidate next{{static_cast<uint32_t>(x), static_cast<uint32_t>(y), static_cast<uint32_t>(o),
                                static_cast<uint32_t>(t), static_cast<float>(b1), static_cast<float>(b2), covered},
                               d2};
          if (slot[i] == UINT32_MAX) {
            slot[i] = static_cast<uint32_t>(candidates.size());
            candidates.push_back(next);
            continue;
          }
          // First covering triangle wins; otherwise the nearest, the first on ties.
          Candidate& best = candidates[slot[i]];
          if (best.texel.centre_covered) continue;
          if (covered || d2 < best.distance2) best = next;
        }
    }
  }
  std::vector<LightmapTexel> texels;
  texels.reserve(candidates.size());
  for (uint32_t s : slot)
    if (s != UINT32_MAX) texels.push_back(candidates[s].texel);
  return texels;
}

}  // namespace obscura
