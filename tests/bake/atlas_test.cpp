#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <tuple>

#include "bake/lightmap_atlas.h"
#include "core/error.h"
#include "geometry/primitives.h"

namespace obscura {
namespace {

Scene scene_of(std::vector<TriangleMesh> meshes) {
  Scene s;
  s.source = "test:atlas";
  s.add_material(Material{});
  for (size_t i = 0; i < meshes.size(); ++i)
    s.objects.push_back({"object" + std::to_string(i), std::move(meshes[i]), 0});
  return s;
}

AtlasOptions by_resolution(int r, int padding = 2) {
  AtlasOptions o;
  o.resolution = r;
  o.padding = padding;
  return o;
}
AtlasOptions by_density(float tpu, int padding = 2) {
  AtlasOptions o;
  o.texels_per_unit = tpu;
  o.padding = padding;
  return o;
}

double uv_area(Vec2 a, Vec2 b, Vec2 c) {
  return 0.5 * std::fabs((static_cast<double>(b.x) - a.x) * (static_cast<double>(c.y) - a.y) -
                         (static_cast<double>(b.y) - a.y) * (static_cast<double>(c.x) - a.x));
}

// Chart id of every (object, triangle): corners with the same position and the same uv belong to
// the same chart (a chart's seam repeats positions with different uvs).
std::vector<std::vector<int>> chart_ids(const Scene& scene, const LightmapAtlas& atlas, int& count) {
  std::vector<int> parent;
  const auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  std::map<std::tuple<size_t, float, float, float, float, float>, int> corner_of;
  std::vector<std::vector<int>> first(scene.objects.size());
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const TriangleMesh& m = scene.objects[o].mesh;
    for (size_t t = 0; t < m.triangle_count(); ++t) {
      const int tri = static_cast<int>(parent.size());
      parent.push_back(tri);
      first[o].push_back(tri);
      for (int k = 0; k < 3; ++k) {
        const Vec3 p = m.positions[m.indices[3 * t + k]];
        const Vec2 uv = atlas.corner_uvs[o][3 * t + k];
        const auto [it, inserted] = corner_of.insert({{o, p.x, p.y, p.z, uv.x, uv.y}, tri});
        if (!inserted) parent[find(tri)] = find(it->second);
      }
    }
  }
  std::map<int, int> ids;
  std::vector<std::vector<int>> result(scene.objects.size());
  for (size_t o = 0; o < scene.objects.size(); ++o)
    for (int tri : first[o]) result[o].push_back(ids.emplace(find(tri), static_cast<int>(ids.size())).first->second);
  count = static_cast<int>(ids.size());
  return result;
}

// Texels touched by the triangles of one chart (rasterising an atlas with every other triangle
// collapsed to a point).
std::vector<std::pair<int, int>> chart_texels(const Scene& scene, const LightmapAtlas& atlas,
                                              const std::vector<std::vector<int>>& ids, int chart) {
  LightmapAtlas only = atlas;
  for (size_t o = 0; o < ids.size(); ++o)
    for (size_t t = 0; t < ids[o].size(); ++t)
      if (ids[o][t] != chart)
        only.corner_uvs[o][3 * t] = only.corner_uvs[o][3 * t + 1] = only.corner_uvs[o][3 * t + 2] = {0, 0};
  std::vector<std::pair<int, int>> texels;
  for (const LightmapTexel& t : rasterize_atlas(scene, only))
    texels.push_back({static_cast<int>(t.x), static_cast<int>(t.y)});
  return texels;
}

// How many triangles cover each texel centre strictly inside (a tolerance of 1e-4 texels).
std::vector<int> centre_cover_counts(const Scene& scene, const LightmapAtlas& atlas) {
  const int w = atlas.width, h = atlas.height;
  std::vector<int> count(static_cast<size_t>(w) * h, 0);
  for (size_t o = 0; o < scene.objects.size(); ++o)
    for (size_t t = 0; t < scene.objects[o].mesh.triangle_count(); ++t) {
      std::array<std::array<double, 2>, 3> p;
      for (int k = 0; k < 3; ++k)
        p[k] = {atlas.corner_uvs[o][3 * t + k].x * double(w), (1 - atlas.corner_uvs[o][3 * t + k].y) * double(h)};
      const auto edge = [](std::array<double, 2> a, std::array<double, 2> b, double x, double y) {
        return (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]);
      };
      const double area = edge(p[0], p[1], p[2][0], p[2][1]);
      if (std::fabs(area) < 1e-9) continue;
      const double s = area > 0 ? 1 : -1;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const double cx = x + 0.5, cy = y + 0.5;
          bool inside = true;
          for (int k = 0; k < 3; ++k) {
            const auto a = p[k], b = p[(k + 1) % 3];
            const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
            inside = inside && s * edge(a, b, cx, cy) > 1e-4 * len;
          }
          count[static_cast<size_t>(y) * w + x] += inside;
        }
    }
  return count;
}

TriangleMesh sphere() { return make_sphere({0, 0, 0}, 1.0f, 48, 24); }
TriangleMesh box() { return make_box({0, 0, 0}, {1, 2, 3}); }

// A ramp winding twice round the y axis: its normals stay near +y, but flattened onto the xz plane
// the two turns fall on top of each other, so one chart must become several.
TriangleMesh double_helix_ramp() {
  TriangleMesh m;
  const int steps = 96;
  for (int i = 0; i <= steps; ++i) {
    const float a = 4 * 3.14159265f * i / steps, y = 0.08f * a;
    m.positions.push_back({std::cos(a), y, -std::sin(a)});
    m.positions.push_back({2 * std::cos(a), y, -2 * std::sin(a)});
  }
  for (uint32_t i = 0; i < steps; ++i) {
    const uint32_t a = 2 * i, b = 2 * i + 1, c = 2 * i + 3, d = 2 * i + 2;
    m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
  }
  return m;
}

TEST(Atlas, BoxGivesSixCharts) {
  Warnings w;
  const LightmapAtlas a = build_atlas(scene_of({box()}), by_density(16), w);
  EXPECT_TRUE(a.generated);
  EXPECT_EQ(a.chart_count, 6u);
  EXPECT_TRUE(w.empty());
}

TEST(Atlas, SphereGivesAFewDozenCharts) {
  Warnings w;
  const LightmapAtlas a = build_atlas(scene_of({sphere()}), by_resolution(256), w);
  EXPECT_GE(a.chart_count, 6u);
  EXPECT_LE(a.chart_count, 80u);
}

void expect_charts_apart(const Scene& scene, const LightmapAtlas& atlas, int padding) {
  int count = 0;
  const auto ids = chart_ids(scene, atlas, count);
  EXPECT_EQ(static_cast<uint32_t>(count), atlas.chart_count);
  std::vector<int> owner(static_cast<size_t>(atlas.width) * atlas.height, -1);
  const int grow = padding / 2;
  for (int c = 0; c < count; ++c) {
    std::set<std::pair<int, int>> claimed;
    for (const auto& [x, y] : chart_texels(scene, atlas, ids, c)) {
      EXPECT_GE(x, padding);
      EXPECT_GE(y, padding);
      EXPECT_LT(x, atlas.width - padding);
      EXPECT_LT(y, atlas.height - padding);
      for (int dy = -grow; dy <= grow; ++dy)
        for (int dx = -grow; dx <= grow; ++dx) claimed.insert({x + dx, y + dy});
    }
    for (const auto& [x, y] : claimed) {
      int& o = owner[static_cast<size_t>(y) * atlas.width + x];
      EXPECT_EQ(o, -1) << "texel " << x << "," << y << " claimed by charts " << o << " and " << c;
      o = c;
    }
  }
  for (int n : centre_cover_counts(scene, atlas)) ASSERT_LE(n, 1) << "triangles overlap in the atlas";
}

TEST(Atlas, BoxChartsDoNotOverlap) {
  Warnings w;
  const Scene s = scene_of({box()});
  expect_charts_apart(s, build_atlas(s, by_resolution(128, 4), w), 4);
}

TEST(Atlas, SphereChartsDoNotOverlap) {
  Warnings w;
  const Scene s = scene_of({sphere()});
  expect_charts_apart(s, build_atlas(s, by_resolution(256, 4), w), 4);
}

TEST(Atlas, FoldedChartIsSplit) {
  Warnings w;
  const Scene s = scene_of({double_helix_ramp()});
  const LightmapAtlas a = build_atlas(s, by_resolution(256, 2), w);
  EXPECT_GE(a.chart_count, 2u);
  expect_charts_apart(s, a, 2);
}

TEST(Atlas, UvAreaFollowsWorldArea) {
  const float cos_cone = std::cos(45.0f * 3.14159265f / 180);
  for (const TriangleMesh& mesh : {box(), sphere(), double_helix_ramp()}) {
    Warnings w;
    const Scene s = scene_of({mesh});
    const LightmapAtlas a = build_atlas(s, by_density(40), w);
    EXPECT_FLOAT_EQ(a.texels_per_unit, 40);
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
      const double texels =
          uv_area(a.corner_uvs[0][3 * t], a.corner_uvs[0][3 * t + 1], a.corner_uvs[0][3 * t + 2]) * a.width * a.height;
      const double ratio = texels / (mesh.triangle_area(t) * 40.0 * 40.0);
      EXPECT_GE(ratio, cos_cone - 1e-3) << "triangle " << t;
      EXPECT_LE(ratio, 1 + 1e-3) << "triangle " << t;
    }
  }
}

TEST(Atlas, FitsTheRequestedResolution) {
  Warnings w;
  const Scene s = scene_of({sphere(), box()});
  const LightmapAtlas a = build_atlas(s, by_resolution(300), w);
  EXPECT_EQ(a.width, 300);
  EXPECT_EQ(a.height, 300);
  EXPECT_GT(a.texels_per_unit, 0);
  double used = 0;
  for (size_t o = 0; o < s.objects.size(); ++o)
    for (size_t i = 0; i < a.corner_uvs[o].size(); i += 3) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_GE(a.corner_uvs[o][i + k].x, 0);
        EXPECT_LE(a.corner_uvs[o][i + k].x, 1);
        EXPECT_GE(a.corner_uvs[o][i + k].y, 0);
        EXPECT_LE(a.corner_uvs[o][i + k].y, 1);
      }
      used += uv_area(a.corner_uvs[o][i], a.corner_uvs[o][i + 1], a.corner_uvs[o][i + 2]);
    }
  EXPECT_GT(used, 0.35) << "the packing wastes most of the atlas";
}

TEST(Atlas, DensityGivesASmallSquare) {
  Warnings w;
  const Scene s = scene_of({box()});
  const LightmapAtlas a = build_atlas(s, by_density(20), w);
  EXPECT_EQ(a.width, a.height);
  // 22 m^2 of faces at 400 texels per m^2: 8800 texels, so at least 94^2, and not much more.
  EXPECT_GE(a.width, 94);
  EXPECT_LE(a.width, 160);
}

TEST(Atlas, UvSetsAreUsedVerbatim) {
  TriangleMesh m = box();
  m.lightmap_uvs.resize(m.positions.size());
  for (size_t i = 0; i < m.positions.size(); ++i) m.lightmap_uvs[i] = {0.01f * i, 0.5f - 0.01f * i};
  const Scene s = scene_of({m});
  for (const std::string set : {"0", "1", "auto"}) {
    Warnings w;
    AtlasOptions o = by_resolution(64);
    o.uv_set = set;
    const LightmapAtlas a = build_atlas(s, o, w);
    EXPECT_FALSE(a.generated);
    EXPECT_EQ(a.width, 64);
    const auto& uvs = set == "0" ? m.uvs : m.lightmap_uvs;
    ASSERT_EQ(a.corner_uvs[0].size(), m.indices.size());
    for (size_t i = 0; i < m.indices.size(); ++i) {
      EXPECT_EQ(a.corner_uvs[0][i].x, uvs[m.indices[i]].x);
      EXPECT_EQ(a.corner_uvs[0][i].y, uvs[m.indices[i]].y);
    }
  }
}

TEST(Atlas, UvsOutsideTheAtlasAreWarnedAbout) {
  TriangleMesh m = box();
  m.uvs[0] = {1.5f, 0.5f};
  const Scene s = scene_of({m});
  AtlasOptions o = by_density(10);
  o.uv_set = "0";
  Warnings w;
  build_atlas(s, o, w);
  ASSERT_EQ(w.summary().size(), 1u);
  EXPECT_NE(w.summary()[0].find("outside [0,1]"), std::string::npos);
}

TEST(Atlas, AutoGeneratesWhenSomeObjectLacksLightmapUvs) {
  TriangleMesh with = box();
  with.lightmap_uvs = with.uvs;
  const Scene s = scene_of({with, sphere()});
  Warnings w;
  const LightmapAtlas a = build_atlas(s, by_resolution(256), w);
  EXPECT_TRUE(a.generated);
  EXPECT_EQ(w.summary().size(), 1u);
}

TEST(Atlas, BadOptionsAreInputErrors) {
  const Scene s = scene_of({box()});
  Warnings w;
  AtlasOptions missing = by_resolution(64);
  missing.uv_set = "1";
  EXPECT_THROW(build_atlas(s, missing, w), InputError);
  AtlasOptions unknown = by_resolution(64);
  unknown.uv_set = "2";
  EXPECT_THROW(build_atlas(s, unknown, w), InputError);
  EXPECT_THROW(build_atlas(s, AtlasOptions{}, w), InputError);
  AtlasOptions both = by_resolution(64);
  both.texels_per_unit = 3;
  EXPECT_THROW(build_atlas(s, both, w), InputError);
  EXPECT_THROW(build_atlas(s, by_resolution(20000), w), InputError);
  EXPECT_THROW(build_atlas(s, by_density(1e5f), w), InputError);
  EXPECT_THROW(build_atlas(s, by_resolution(8, 4), w), InputError);  // six charts cannot fit
}

TEST(Atlas, ZeroAreaTrianglesAreLeftOutWithOneWarning) {
  TriangleMesh m = box();
  m.positions.push_back({5, 5, 5});
  for (int i = 0; i < 3; ++i)
    m.indices.insert(m.indices.end(), {0, 1, static_cast<uint32_t>(m.positions.size() - 1)}),
        m.indices.insert(m.indices.end(), {0, 0, 0});
  Warnings w;
  const LightmapAtlas a = build_atlas(scene_of({m}), by_resolution(64), w);
  EXPECT_EQ(w.summary().size(), 1u);
  // The six faces and the three copies of the added triangle: they share their edges three ways,
  // which no chart crosses.
  EXPECT_EQ(a.chart_count, 9u);
}

TEST(Atlas, IsDeterministic) {
  const Scene s = scene_of({sphere(), box(), double_helix_ramp(), make_sphere({3, 0, 0}, 0.5f, 20, 10)});
  Warnings w;
  // The same atlas and texels on one thread as on all of them.
  LightmapAtlas a;
  std::vector<LightmapTexel> ta;
  tbb::task_arena(1).execute([&] {
    a = build_atlas(s, by_resolution(512), w);
    ta = rasterize_atlas(s, a);
  });
  const LightmapAtlas b = build_atlas(s, by_resolution(512), w);
  const std::vector<LightmapTexel> tb = rasterize_atlas(s, b);
  EXPECT_EQ(a.chart_count, b.chart_count);
  EXPECT_EQ(a.texels_per_unit, b.texels_per_unit);
  for (size_t o = 0; o < s.objects.size(); ++o)
    for (size_t i = 0; i < a.corner_uvs[o].size(); ++i) {
      EXPECT_EQ(a.corner_uvs[o][i].x, b.corner_uvs[o][i].x);
      EXPECT_EQ(a.corner_uvs[o][i].y, b.corner_uvs[o][i].y);
    }
  ASSERT_EQ(ta.size(), tb.size());
  for (size_t i = 0; i < ta.size(); ++i) {
    EXPECT_EQ(ta[i].x, tb[i].x);
    EXPECT_EQ(ta[i].y, tb[i].y);
    EXPECT_EQ(ta[i].object, tb[i].object);
    EXPECT_EQ(ta[i].triangle, tb[i].triangle);
    EXPECT_EQ(ta[i].b1, tb[i].b1);
    EXPECT_EQ(ta[i].b2, tb[i].b2);
    EXPECT_EQ(ta[i].centre_covered, tb[i].centre_covered);
  }
}

TEST(Atlas, RasterizeCoversEveryCentreOnceAndMarksEdges) {
  const Scene s = scene_of({sphere(), box()});
  Warnings w;
  const LightmapAtlas a = build_atlas(s, by_resolution(200), w);
  const std::vector<LightmapTexel> texels = rasterize_atlas(s, a);
  const std::vector<int> cover = centre_cover_counts(s, a);
  std::vector<int> seen(cover.size(), 0);
  size_t previous = 0, edges = 0;
  for (size_t i = 0; i < texels.size(); ++i) {
    const LightmapTexel& t = texels[i];
    ASSERT_LT(t.x, static_cast<uint32_t>(a.width));
    ASSERT_LT(t.y, static_cast<uint32_t>(a.height));
    const size_t index = static_cast<size_t>(t.y) * a.width + t.x;
    if (i > 0) EXPECT_GT(index, previous) << "not row-major, or a texel twice";
    previous = index;
    ++seen[index];
    // The surface point the texel stands for, back in texel units.
    const auto& c = a.corner_uvs[t.object];
    const float b0 = 1 - t.b1 - t.b2;
    EXPECT_GE(t.b1, -1e-5f);
    EXPECT_GE(t.b2, -1e-5f);
    EXPECT_GE(b0, -1e-5f);
    const Vec2 uv = c[3 * t.triangle] * b0 + c[3 * t.triangle + 1] * t.b1 + c[3 * t.triangle + 2] * t.b2;
    const double px = uv.x * a.width, py = (1 - uv.y) * a.height;
    const double d = std::hypot(px - (t.x + 0.5), py - (t.y + 0.5));
    if (t.centre_covered) {
      EXPECT_LT(d, 1e-3);
    } else {
      ++edges;
      EXPECT_GT(d, -1e-6);
      EXPECT_LT(d, 0.7072) << "the nearest point of a touching triangle is within half a diagonal";
      EXPECT_EQ(cover[index], 0);
    }
    if (cover[index] > 0) EXPECT_TRUE(t.centre_covered);
  }
  for (size_t i = 0; i < cover.size(); ++i)
    if (cover[i] > 0) EXPECT_EQ(seen[i], 1) << "texel " << i % a.width << "," << i / a.width;
  EXPECT_GT(edges, 0u);
}

// Area of the part of texel (x, y) inside the triangle (texel units), by clipping the square.
double overlap_area(const std::array<std::array<double, 2>, 3>& tri, int x, int y) {
  std::vector<std::array<double, 2>> poly = {
      {double(x), double(y)}, {x + 1.0, double(y)}, {x + 1.0, y + 1.0}, {double(x), y + 1.0}};
  const double orientation =
      (tri[1][0] - tri[0][0]) * (tri[2][1] - tri[0][1]) - (tri[1][1] - tri[0][1]) * (tri[2][0] - tri[0][0]);
  for (int k = 0; k < 3; ++k) {
    const auto a = tri[k], b = tri[(k + 1) % 3];
    const auto side = [&](std::array<double, 2> p) {
      return orientation * ((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]));
    };
    std::vector<std::array<double, 2>> out;
    for (size_t i = 0; i < poly.size(); ++i) {
      const auto p = poly[i], q = poly[(i + 1) % poly.size()];
      const double sp = side(p), sq = side(q);
      if (sp >= 0) out.push_back(p);
      if ((sp >= 0) != (sq >= 0)) {
        const double t = sp / (sp - sq);
        out.push_back({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])});
      }
    }
    poly = out;
  }
  double area = 0;
  for (size_t i = 0; i < poly.size(); ++i) {
    const auto p = poly[i], q = poly[(i + 1) % poly.size()];
    area += p[0] * q[1] - q[0] * p[1];
  }
  return std::fabs(area) / 2;
}

TEST(Atlas, RasterizeIsConservative) {
  // One triangle with its own uvs in a 16 x 16 atlas: every texel it overlaps, no other.
  TriangleMesh m = make_quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  m.uvs = {{0.13f, 0.07f}, {0.91f, 0.17f}, {0.77f, 0.95f}, {0.1f, 0.9f}};
  m.indices.resize(3);
  const Scene s = scene_of({m});
  AtlasOptions o = by_resolution(16);
  o.uv_set = "0";
  Warnings w;
  const std::vector<LightmapTexel> texels = rasterize_atlas(s, build_atlas(s, o, w));
  std::array<std::array<double, 2>, 3> tri;
  for (int k = 0; k < 3; ++k) tri[k] = {m.uvs[k].x * 16.0, (1 - m.uvs[k].y) * 16.0};
  std::set<std::pair<uint32_t, uint32_t>> expected, got, covered;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x)
      if (overlap_area(tri, x, y) > 1e-9) expected.insert({x, y});
  for (const LightmapTexel& t : texels) {
    got.insert({t.x, t.y});
    if (t.centre_covered) covered.insert({t.x, t.y});
  }
  EXPECT_EQ(got, expected);
  EXPECT_LT(covered.size(), got.size());
}

TEST(Atlas, RasterizeClipsUvsOutsideTheAtlas) {
  TriangleMesh m = make_quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  m.uvs = {{-1e9f, 0.5f}, {0.5f, -3.0f}, {1e9f, 1e9f}, {0.5f, 0.5f}};
  const Scene s = scene_of({m});
  LightmapAtlas a;
  a.width = a.height = 8;
  a.corner_uvs = {{m.uvs[0], m.uvs[1], m.uvs[2], m.uvs[0], m.uvs[2], m.uvs[3]}};
  const std::vector<LightmapTexel> texels = rasterize_atlas(s, a);
  EXPECT_FALSE(texels.empty());
  for (const LightmapTexel& t : texels) {
    EXPECT_LT(t.x, 8u);
    EXPECT_LT(t.y, 8u);
  }
}

TEST(Atlas, FillReplacesInvalidTexelsFromValidNeighbours) {
  const int w = 7, h = 7;
  std::vector<float> r(w * h, -1), g(w * h, -1);
  std::vector<TexelState> state(w * h, TexelState::Empty);
  // A 5 x 5 chart at (1,1) whose centre 3 x 3 is invalid; values x + 10 y.
  for (int y = 1; y <= 5; ++y)
    for (int x = 1; x <= 5; ++x) {
      const bool inner = x >= 2 && x <= 4 && y >= 2 && y <= 4;
      state[y * w + x] = inner ? TexelState::Invalid : TexelState::Valid;
      r[y * w + x] = inner ? 1000.0f : static_cast<float>(x + 10 * y);
      g[y * w + x] = inner ? 1000.0f : 1.0f;
    }
  fill_and_dilate({&r, &g}, state, w, h, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool chart = x >= 1 && x <= 5 && y >= 1 && y <= 5;
      EXPECT_EQ(state[y * w + x], chart ? TexelState::Valid : TexelState::Empty);
      if (chart) EXPECT_FLOAT_EQ(g[y * w + x], 1.0f);
      if (!chart) EXPECT_EQ(r[y * w + x], -1.0f);
    }
  // (2,2)'s valid neighbours: (1,1) (2,1) (3,1) (1,2) (1,3) = 11 12 13 21 31, mean 17.6.
  EXPECT_FLOAT_EQ(r[2 * w + 2], 17.6f);
  // The centre is filled in the second ring from its eight filled neighbours: finite, in range.
  EXPECT_GT(r[3 * w + 3], 11);
  EXPECT_LT(r[3 * w + 3], 55);
}

TEST(Atlas, DilationPadsExactlyPaddingTexels) {
  const int w = 20, h = 20;
  std::vector<float> v(w * h, 0);
  std::vector<TexelState> state(w * h, TexelState::Empty);
  for (int y = 8; y <= 11; ++y)
    for (int x = 8; x <= 11; ++x) state[y * w + x] = TexelState::Valid, v[y * w + x] = 3;
  // A chart whose texels are all invalid stays as it is.
  state[1 * w + 1] = TexelState::Invalid;
  fill_and_dilate({&v}, state, w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int d = std::max({8 - x, x - 11, 8 - y, y - 11, 0});
      if (x == 1 && y == 1) {
        EXPECT_EQ(state[y * w + x], TexelState::Invalid);
        continue;
      }
      EXPECT_EQ(state[y * w + x], d <= 3 ? TexelState::Valid : TexelState::Empty) << x << "," << y;
      EXPECT_FLOAT_EQ(v[y * w + x], d <= 3 ? 3.0f : 0.0f);
    }
}

TEST(Atlas, LargeSphere) {
  const TriangleMesh m = make_sphere({0, 0, 0}, 1.0f, 450, 224);
  ASSERT_GE(m.triangle_count(), 200000u);
  const Scene s = scene_of({m});
  Warnings w;
  const auto start = std::chrono::steady_clock::now();
  const LightmapAtlas a = build_atlas(s, by_resolution(2048), w);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::vector<LightmapTexel> texels = rasterize_atlas(s, a);
  std::cout << m.triangle_count() << " triangles: " << a.chart_count << " charts, " << a.texels_per_unit
            << " texels per unit, " << seconds << " s; " << texels.size() << " texels\n";
  EXPECT_GT(a.chart_count, 0u);
  EXPECT_GT(texels.size(), 1000000u);
}

}  // namespace
}  // namespace obscura
