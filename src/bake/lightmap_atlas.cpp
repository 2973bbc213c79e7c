// build_atlas: the options, the choice between the meshes' own UVs and generated charts, and where
// each generated chart's triangles land in the atlas.
#include "bake/lightmap_atlas.h"

#include <cmath>
#include <numeric>

#include "bake/atlas_charts.h"
#include "core/error.h"

namespace obscura {
namespace {

const std::vector<Vec2>& uv_set(const TriangleMesh& m, int set) { return set == 0 ? m.uvs : m.lightmap_uvs; }
bool has_uv_set(const TriangleMesh& m, int set) {
  return m.triangle_count() == 0 || (!uv_set(m, set).empty() && uv_set(m, set).size() == m.positions.size());
}

float uv_area(Vec2 a, Vec2 b, Vec2 c) {
  return 0.5f * std::fabs((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
}

// Islands of a mesh's UV set: triangles joined through shared vertex indices. Numbers each
// triangle's island from `first` (in order of first appearance) and returns the island count.
uint32_t number_islands(const TriangleMesh& m, uint32_t first, std::vector<uint32_t>& triangle_island) {
  std::vector<uint32_t> parent(m.positions.size());
  std::iota(parent.begin(), parent.end(), 0u);
  const auto find = [&](uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (size_t i = 0; i < m.indices.size(); i += 3)
    for (int k = 1; k < 3; ++k) {
      const uint32_t a = find(m.indices[i]), b = find(m.indices[i + k]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  constexpr uint32_t kNone = ~0u;
  std::vector<uint32_t> island(m.positions.size(), kNone);
  uint32_t islands = 0;
  triangle_island.assign(m.triangle_count(), 0);
  for (size_t i = 0; i < m.indices.size(); ++i) {
    const uint32_t r = find(m.indices[i]);
    if (island[r] == kNone) island[r] = islands++;
    triangle_island[i / 3] = first + island[r];
  }
  return islands;
}

LightmapAtlas from_uv_set(const Scene& scene, const AtlasOptions& options, int set, Warnings& warnings) {
  LightmapAtlas atlas;
  double world = 0, uv = 0;
  size_t outside = 0;
  std::string first_outside;
  atlas.corner_uvs.resize(scene.objects.size());
  atlas.triangle_chart.resize(scene.objects.size());
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const TriangleMesh& m = scene.objects[o].mesh;
    if (m.triangle_count() == 0) continue;
    const std::vector<Vec2>& uvs = uv_set(m, set);
    auto& corners = atlas.corner_uvs[o];
    corners.resize(m.indices.size());
    for (size_t i = 0; i < m.indices.size(); ++i) corners[i] = uvs[m.indices[i]];
    for (size_t t = 0; t < m.triangle_count(); ++t) {
      world += m.triangle_area(t);
      uv += uv_area(corners[3 * t], corners[3 * t + 1], corners[3 * t + 2]);
      bool inside = true;
      for (int k = 0; k < 3; ++k) {
        const Vec2 c = corners[3 * t + k];
        inside = inside && c.x >= 0 && c.x <= 1 && c.y >= 0 && c.y <= 1;
      }
      if (!inside && outside++ == 0)
        first_outside = "object '" + scene.objects[o].name + "' triangle " + std::to_string(t);
    }
    atlas.chart_count += number_islands(m, atlas.chart_count, atlas.triangle_chart[o]);
  }
  if (outside > 0)
    warnings.add("triangles with UVs outside [0,1], cut off by the lightmap atlas", first_outside, outside);
  int resolution = options.resolution;
  if (resolution == 0) {
    if (!(uv > 0) || !(world > 0))
      throw InputError(scene.source, "--uv-set", "UV set " + std::to_string(set) + " covers no area");
    const double r = std::ceil(options.texels_per_unit * std::sqrt(world / uv));
    if (r > atlas::kMaxResolution)
      throw InputError(
          scene.source, "--texels-per-unit",
          "the atlas would exceed " + std::to_string(atlas::kMaxResolution) + "^2 texels; lower the density");
    resolution = std::max(1, static_cast<int>(r));
  }
  atlas.width = atlas.height = resolution;
  atlas.texels_per_unit = world > 0 ? static_cast<float>(resolution * std::sqrt(uv / world)) : 0;
  return atlas;
}

LightmapAtlas generate(const Scene& scene, const AtlasOptions& options, Warnings& warnings) {
  size_t zero_area = 0;
  const std::vector<atlas::Chart> charts = atlas::make_charts(scene, zero_area);
  if (zero_area > 0) warnings.add("zero-area triangles left out of the lightmap atlas", scene.source, zero_area);
  LightmapAtlas out;
  out.generated = true;
  out.chart_count = static_cast<uint32_t>(charts.size());
  std::vector<atlas::ChartPlacement> placements;
  float s = options.texels_per_unit;
  int r = options.resolution;
  if (charts.empty()) {
    if (r == 0) r = std::max(1, 2 * options.padding + 1);
  } else if (r > 0) {
    s = atlas::fit_density(charts, r, options.padding, scene.source, placements);
  } else {
    r = atlas::fit_resolution(charts, s, options.padding, scene.source, placements);
  }
  out.width = out.height = r;
  out.texels_per_unit = s;
  out.corner_uvs.resize(scene.objects.size());
  out.triangle_chart.resize(scene.objects.size());
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    out.corner_uvs[o].assign(scene.objects[o].mesh.indices.size(), Vec2(0, 0));
    out.triangle_chart[o].assign(scene.objects[o].mesh.triangle_count(), 0);
  }
  for (size_t i = 0; i < charts.size(); ++i) {
    const atlas::Chart& c = charts[i];
    const atlas::ChartPlacement& p = placements[i];
    // The chart centred in its box; texel rows count down from the top, v counts up.
    const double ox = p.x + 0.5 * (p.width - static_cast<double>(c.width) * s);
    const double oy = p.y + 0.5 * (p.height - static_cast<double>(c.height) * s);
    auto& corners = out.corner_uvs[c.object];
    for (uint32_t t : c.triangles) out.triangle_chart[c.object][t] = static_cast<uint32_t>(i);
    for (size_t t = 0; t < c.triangles.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const Vec2 w = c.uvs[3 * t + k];
        const double x = ox + static_cast<double>(w.x) * s, y = oy + (static_cast<double>(c.height) - w.y) * s;
        corners[3 * c.triangles[t] + k] = {static_cast<float>(x / r), static_cast<float>(1 - y / r)};
      }
  }
  return out;
}

}  // namespace

LightmapAtlas build_atlas(const Scene& scene, const AtlasOptions& options, Warnings& warnings) {
  if (!(options.texels_per_unit >= 0) || !std::isfinite(options.texels_per_unit))
    throw InputError(scene.source, "--texels-per-unit", "must be a positive number");
  if (options.resolution < 0) throw InputError(scene.source, "--resolution", "must be positive");
  if ((options.texels_per_unit > 0) == (options.resolution > 0))
    throw InputError(scene.source, "--texels-per-unit", "give exactly one of --texels-per-unit and --resolution");
  if (options.resolution > atlas::kMaxResolution)
    throw InputError(scene.source, "--resolution", "at most " + std::to_string(atlas::kMaxResolution));
  if (options.padding < 0) throw InputError(scene.source, "--padding", "must not be negative");

  if (options.uv_set == "0" || options.uv_set == "1") {
    const int set = options.uv_set == "0" ? 0 : 1;
    for (const SceneObject& o : scene.objects)
      if (!has_uv_set(o.mesh, set))
        throw InputError(scene.source, "--uv-set",
                         "object '" + o.name + "' has no UV set " + options.uv_set +
                             (set == 0 ? " (texture coordinates)" : " (lightmap UVs)"));
    return from_uv_set(scene, options, set, warnings);
  }
  if (options.uv_set != "auto")
    throw InputError(scene.source, "--uv-set", "'" + options.uv_set + "' is not one of auto, 0, 1");
  size_t missing = 0, present = 0;
  std::string first_missing;
  for (const SceneObject& o : scene.objects) {
    if (o.mesh.triangle_count() == 0) continue;
    if (has_uv_set(o.mesh, 1)) {
      ++present;
    } else {
      if (missing++ == 0) first_missing = o.name;
    }
  }
  if (missing == 0 && present > 0) return from_uv_set(scene, options, 1, warnings);
  if (present > 0)
    warnings.add("objects without lightmap UVs, so charts were generated for the whole scene", first_missing, missing);
  return generate(scene, options, warnings);
}

}  // namespace obscura
