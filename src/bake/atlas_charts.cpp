// Chart generation for a lightmap atlas: weld by position, flood-fill triangles across shared edges
// while their normals stay inside a cone, flatten each chart onto a plane, split it where the
// flattening folds over itself, and turn it to a small bounding rectangle.
#include "bake/atlas_charts.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <numeric>

#include "core/frame.h"

namespace obscura::atlas {
namespace {

constexpr double kPi = 3.14159265358979323846;

uint32_t float_key(float f) {
  if (f == 0) f = 0;  // -0 and +0 are the same position
  return std::bit_cast<uint32_t>(f);
}

// welded[v]: the smallest vertex index with exactly v's position (meshes are split at normal and
// uv seams, so equal indices are not enough to find neighbours).
std::vector<uint32_t> weld(const std::vector<Vec3>& p) {
  using Key = std::array<uint32_t, 3>;
  const auto key = [&](uint32_t i) { return Key{float_key(p[i].x), float_key(p[i].y), float_key(p[i].z)}; };
  std::vector<uint32_t> order(p.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    const Key ka = key(a), kb = key(b);
    return ka != kb ? ka < kb : a < b;
  });
  std::vector<uint32_t> welded(p.size());
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    const Key k = key(order[i]);
    while (j < order.size() && key(order[j]) == k) welded[order[j++]] = order[i];
    i = j;
  }
  return welded;
}

// Triangles sharing a manifold edge (exactly two triangles on it), as compressed rows.
struct Adjacency {
  std::vector<uint32_t> start;  // triangle t's neighbours: neighbours[start[t] .. start[t + 1])
  std::vector<uint32_t> neighbours;
};

Adjacency edge_adjacency(const std::vector<uint32_t>& indices, const std::vector<uint32_t>& welded) {
  const size_t n = indices.size() / 3;
  struct Edge {
    uint64_t key;
    uint32_t triangle;
  };
  std::vector<Edge> edges;
  edges.reserve(3 * n);
  for (size_t t = 0; t < n; ++t)
    for (int k = 0; k < 3; ++k) {
      const uint64_t a = welded[indices[3 * t + k]], b = welded[indices[3 * t + (k + 1) % 3]];
      if (a != b) edges.push_back({std::min(a, b) << 32 | std::max(a, b), static_cast<uint32_t>(t)});
    }
  std::sort(edges.begin(), edges.end(),
            [](const Edge& a, const Edge& b) { return a.key != b.key ? a.key < b.key : a.triangle < b.triangle; });
  Adjacency adj;
  adj.start.assign(n + 1, 0);
  std::vector<std::pair<uint32_t, uint32_t>> pairs;
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j].key == edges[i].key) ++j;
    if (j - i == 2 && edges[i].triangle != edges[i + 1].triangle) {
      pairs.push_back({edges[i].triangle, edges[i + 1].triangle});
      pairs.push_back({edges[i + 1].triangle, edges[i].triangle});
    }
    i = j;
  }
  for (const auto& [a, b] : pairs) ++adj.start[a + 1];
  for (size_t t = 0; t < n; ++t) adj.start[t + 1] += adj.start[t];
  adj.neighbours.resize(pairs.size());
  std::vector<uint32_t> fill(adj.start.begin(), adj.start.end() - 1);
  for (const auto& [a, b] : pairs) adj.neighbours[fill[a]++] = b;
  return adj;
}

float cross2(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
float dot2(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }

// True when the interiors of the two triangles overlap by more than `eps` (separating axes along
// the six edge normals).
bool triangles_overlap(const Vec2* a, const Vec2* b, float eps) {
  const Vec2* tris[2] = {a, b};
  for (const Vec2* t : tris)
    for (int k = 0; k < 3; ++k) {
      const Vec2 e = t[(k + 1) % 3] - t[k];
      const Vec2 axis(-e.y, e.x);
      const float len = std::sqrt(dot2(axis, axis));
      if (len == 0) continue;
      float min_a = INFINITY, max_a = -INFINITY, min_b = INFINITY, max_b = -INFINITY;
      for (int i = 0; i < 3; ++i) {
        const float pa = dot2(axis, a[i]), pb = dot2(axis, b[i]);
        min_a = std::min(min_a, pa), max_a = std::max(max_a, pa);
        min_b = std::min(min_b, pb), max_b = std::max(max_b, pb);
      }
      if (max_a <= min_b + eps * len || max_b <= min_a + eps * len) return false;
    }
  return true;
}

// A uniform grid over a chart's flattening, to find overlapping triangles without testing all pairs.
class OverlapGrid {
 public:
  OverlapGrid(const std::vector<Vec2>& uvs, size_t triangles) : uvs_(uvs) {
    lo_ = {INFINITY, INFINITY};
    Vec2 hi(-INFINITY, -INFINITY);
    for (const Vec2& p : uvs) {
      lo_ = {std::min(lo_.x, p.x), std::min(lo_.y, p.y)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
    }
    const float extent = std::max({hi.x - lo_.x, hi.y - lo_.y, 1e-30f});
    eps_ = 2e-6f * extent;
    n_ = std::clamp(static_cast<int>(std::ceil(std::sqrt(static_cast<double>(triangles)))), 1, 512);
    scale_ = n_ / extent;
    cells_.resize(static_cast<size_t>(n_) * n_);
    tested_.assign(triangles, 0);
  }

  void clear() {
    for (uint32_t c : used_) cells_[c].clear();
    used_.clear();
  }
  // True when triangle `t` overlaps a triangle inserted since the last clear().
  bool overlaps(uint32_t t) {
    ++query_;
    bool hit = false;
    visit(t, [&](std::vector<uint32_t>& cell) {
      for (uint32_t o : cell) {
        if (tested_[o] == query_) continue;
        tested_[o] = query_;
        if (triangles_overlap(&uvs_[3 * t], &uvs_[3 * o], eps_)) return hit = true;
      }
      return false;
    });
    return hit;
  }
  void insert(uint32_t t) {
    visit(t, [&](std::vector<uint32_t>& cell) {
      if (cell.empty()) used_.push_back(static_cast<uint32_t>(&cell - cells_.data()));
      cell.push_back(t);
      return false;
    });
  }

 private:
  template <class F>
  void visit(uint32_t t, F&& f) {
    const Vec2* p = &uvs_[3 * t];
    const auto cell = [&](float x) { return std::clamp(static_cast<int>(x * scale_), 0, n_ - 1); };
    const int x0 = cell(std::min({p[0].x, p[1].x, p[2].x}) - lo_.x),
              x1 = cell(std::max({p[0].x, p[1].x, p[2].x}) - lo_.x);
    const int y0 = cell(std::min({p[0].y, p[1].y, p[2].y}) - lo_.y),
              y1 = cell(std::max({p[0].y, p[1].y, p[2].y}) - lo_.y);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        if (f(cells_[static_cast<size_t>(y) * n_ + x])) return;
  }

  const std::vector<Vec2>& uvs_;
  Vec2 lo_;
  float eps_ = 0, scale_ = 1;
  int n_ = 1;
  std::vector<std::vector<uint32_t>> cells_;
  std::vector<uint32_t> used_, tested_;
  uint32_t query_ = 0;
};

// Convex hull (Andrew's monotone chain), counter-clockwise, without repeated points.
std::vector<Vec2> convex_hull(std::vector<Vec2> p) {
  std::sort(p.begin(), p.end(), [](Vec2 a, Vec2 b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
  p.erase(std::unique(p.begin(), p.end(), [](Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; }), p.end());
  if (p.size() < 3) return p;
  std::vector<Vec2> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross2(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross2(h[k - 1] - h[k - 2], p[i - 1] - h[k - 2]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// The direction (unit) along which the chart's bounding rectangle is smallest: the minimum-area
// rectangle has a side on a hull edge; at most 256 edges are tried for very round charts.
Vec2 best_axis(const std::vector<Vec2>& hull) {
  Vec2 best(1, 0);
  if (hull.size() < 3) {
    if (hull.size() == 2) {
      const Vec2 e = hull[1] - hull[0];
      const float l = std::sqrt(dot2(e, e));
      if (l > 0) best = e * (1 / l);
    }
    return best;
  }
  const size_t stride = std::max<size_t>(1, hull.size() / 256);
  double best_area = INFINITY;
  for (size_t i = 0; i < hull.size(); i += stride) {
    const Vec2 e = hull[(i + 1) % hull.size()] - hull[i];
    const float l = std::sqrt(dot2(e, e));
    if (l == 0) continue;
    const Vec2 d = e * (1 / l), n(-d.y, d.x);
    float u0 = INFINITY, u1 = -INFINITY, v0 = INFINITY, v1 = -INFINITY;
    for (const Vec2& p : hull) {
      const float u = dot2(p, d), v = dot2(p, n);
      u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
    }
    const double area = static_cast<double>(u1 - u0) * (v1 - v0);
    if (area < best_area) best_area = area, best = d;
  }
  return best;
}

// Turns the chart's uvs to its smallest rectangle, wider than tall, with the lower-left corner at 0.
void orient(Chart& c) {
  Vec2 d = best_axis(convex_hull(c.uvs));
  for (int pass = 0; pass < 2; ++pass) {
    const Vec2 n(-d.y, d.x);
    float u0 = INFINITY, u1 = -INFINITY, v0 = INFINITY, v1 = -INFINITY;
    for (const Vec2& p : c.uvs) {
      const float u = dot2(p, d), v = dot2(p, n);
      u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
    }
    if (pass == 0 && v1 - v0 > u1 - u0) {
      d = n;  // a quarter turn: a rotation, never a mirror
      continue;
    }
    for (Vec2& p : c.uvs) p = {dot2(p, d) - u0, dot2(p, n) - v0};
    c.width = u1 - u0, c.height = v1 - v0;
    return;
  }
}

struct ObjectCharts {
  uint32_t object;
  const TriangleMesh& mesh;
  const Adjacency& adj;
  const std::vector<Vec3>& normal;  // unit geometric normal per triangle
  const std::vector<float>& area;
  std::vector<uint32_t> local;  // triangle -> index in the chart being flattened
  std::vector<uint32_t> stamp;  // triangle -> id of the chart it was last a candidate of
  uint32_t chart_id = 0;

  // Flattens a cone-bounded, edge-connected set of triangles (in flood-fill order), splitting it
  // into connected pieces that do not overlap, and appends them to `out`.
  void flatten(const std::vector<uint32_t>& members, float cos_cone, std::vector<Chart>& out) {
    ++chart_id;
    Vec3 sum(0, 0, 0);
    for (uint32_t t : members) sum += normal[t] * area[t];
    Vec3 axis = normal[members[0]];
    if (const float l = length(sum); l > 0) {
      const Vec3 mean = sum / l;
      bool inside = true;
      for (uint32_t t : members) inside = inside && dot(normal[t], mean) >= cos_cone;
      if (inside) axis = mean;  // else the seed's normal keeps every triangle inside the cone
    }
    const Frame frame(axis);
    const Vec3 origin = mesh.positions[mesh.indices[3 * members[0]]];
    std::vector<Vec2> uvs(3 * members.size());
    for (size_t i = 0; i < members.size(); ++i) {
      local[members[i]] = static_cast<uint32_t>(i);
      stamp[members[i]] = chart_id;
      for (int k = 0; k < 3; ++k) {
        const Vec3 d = mesh.positions[mesh.indices[3 * members[i] + k]] - origin;
        uvs[3 * i + k] = {dot(d, frame.t), dot(d, frame.b)};
      }
    }
    const auto emit = [&](const std::vector<uint32_t>& piece) {
      Chart c;
      c.object = object;
      c.triangles.reserve(piece.size());
      c.uvs.reserve(3 * piece.size());
      for (uint32_t i : piece) {
        c.triangles.push_back(members[i]);
        c.uvs.insert(c.uvs.end(), {uvs[3 * i], uvs[3 * i + 1], uvs[3 * i + 2]});
      }
      orient(c);
      out.push_back(std::move(c));
    };
    if (members.size() == 1) return emit({0});

    OverlapGrid grid(uvs, members.size());
    std::vector<uint8_t> taken(members.size(), 0);
    std::vector<uint32_t> piece;
    for (size_t s = 0; s < members.size(); ++s) {
      if (taken[s]) continue;
      grid.clear();
      piece.assign(1, static_cast<uint32_t>(s));
      taken[s] = 1;
      grid.insert(static_cast<uint32_t>(s));
      for (size_t i = 0; i < piece.size(); ++i) {
        const uint32_t t = members[piece[i]];
        for (uint32_t a = adj.start[t]; a < adj.start[t + 1]; ++a) {
          const uint32_t nb = adj.neighbours[a];
          if (stamp[nb] != chart_id || taken[local[nb]] || grid.overlaps(local[nb])) continue;
          taken[local[nb]] = 1;
          grid.insert(local[nb]);
          piece.push_back(local[nb]);
        }
      }
      emit(piece);
    }
  }
};

// The charts of one object, in flood-fill seed order.
std::vector<Chart> object_charts(const TriangleMesh& mesh, uint32_t object, size_t& zero_area) {
  const float cos_cone = static_cast<float>(std::cos(kChartConeDegrees * kPi / 180));
  std::vector<Chart> charts;
  const size_t n = mesh.triangle_count();
  if (n == 0) return charts;
  const Adjacency adj = edge_adjacency(mesh.indices, weld(mesh.positions));
  std::vector<Vec3> normal(n);
  std::vector<float> area(n);
  std::vector<uint8_t> assigned(n, 0);
  for (size_t t = 0; t < n; ++t) {
    const Vec3 p0 = mesh.positions[mesh.indices[3 * t]];
    const Vec3 c = cross(mesh.positions[mesh.indices[3 * t + 1]] - p0, mesh.positions[mesh.indices[3 * t + 2]] - p0);
    const float l = length(c);
    if (!(l > 0) || !std::isfinite(l)) {
      assigned[t] = 1;
      ++zero_area;
      continue;
    }
    normal[t] = c / l;
    area[t] = l / 2;
  }
  ObjectCharts oc{object, mesh, adj, normal, area, std::vector<uint32_t>(n), std::vector<uint32_t>(n, 0)};
  std::vector<uint32_t> members;
  for (uint32_t seed = 0; seed < n; ++seed) {
    if (assigned[seed]) continue;
    members.assign(1, seed);
    assigned[seed] = 1;
    for (size_t i = 0; i < members.size(); ++i) {
      const uint32_t t = members[i];
      for (uint32_t a = adj.start[t]; a < adj.start[t + 1]; ++a) {
        const uint32_t nb = adj.neighbours[a];
        if (assigned[nb] || dot(normal[nb], normal[seed]) < cos_cone) continue;
        assigned[nb] = 1;
        members.push_back(nb);
      }
    }
    oc.flatten(members, cos_cone, charts);
  }
  return charts;
}

}  // namespace

std::vector<Chart> make_charts(const Scene& scene, size_t& zero_area) {
  // Objects in parallel, each into its own slot, joined in object order: the same charts on any
  // number of threads.
  const size_t objects = scene.objects.size();
  std::vector<std::vector<Chart>> per_object(objects);
  std::vector<size_t> zero(objects, 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, objects, 1), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t o = r.begin(); o != r.end(); ++o)
      per_object[o] = object_charts(scene.objects[o].mesh, static_cast<uint32_t>(o), zero[o]);
  });
  std::vector<Chart> charts;
  size_t total = 0;
  for (const auto& c : per_object) total += c.size();
  charts.reserve(total);
  zero_area = 0;
  for (size_t o = 0; o < objects; ++o) {
    zero_area += zero[o];
    for (Chart& c : per_object[o]) charts.push_back(std::move(c));
  }
  return charts;
}

}  // namespace obscura::atlas
