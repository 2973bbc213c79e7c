#include "bake/bake_elements.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace obscura {

namespace {

// Beyond this a bake would need tens of gigabytes; refuse before allocating.
constexpr size_t kMaxElements = size_t(1) << 28;

Vec3 triangle_normal(const TriangleMesh& mesh, size_t t) {
  const Vec3 a = mesh.positions[mesh.indices[3 * t]], b = mesh.positions[mesh.indices[3 * t + 1]],
             c = mesh.positions[mesh.indices[3 * t + 2]];
  const Vec3 n = cross(b - a, c - a);
  const float len = length(n);
  return len > 0 ? n / len : Vec3{0, 0, 0};
}

// The shading normal at barycentrics (b1, b2), facing the side of `ng`.
Vec3 shading_normal(const TriangleMesh& mesh, const std::vector<Vec3>& normals, size_t t, float b1, float b2, Vec3 ng) {
  const uint32_t i0 = mesh.indices[3 * t], i1 = mesh.indices[3 * t + 1], i2 = mesh.indices[3 * t + 2];
  Vec3 n = normals[i0] * (1 - b1 - b2) + normals[i1] * b1 + normals[i2] * b2;
  const float len = length(n);
  if (!(len > 0)) return ng;
  n = n / len;
  return dot(n, ng) < 0 ? n * -1.0f : n;
}

Vec3 nudge(Vec3 p, Vec3 towards) { return p + (towards - p) * 1e-3f; }

Vec3 point_on(const TriangleMesh& mesh, size_t t, float b1, float b2) {
  return mesh.positions[mesh.indices[3 * t]] * (1 - b1 - b2) + mesh.positions[mesh.indices[3 * t + 1]] * b1 +
         mesh.positions[mesh.indices[3 * t + 2]] * b2;
}

void add_vertices(const Scene& scene, BakeElements& out) {
  size_t total = 0;
  for (size_t obj = 0; obj < scene.objects.size(); ++obj)
    if (out.baked_object[obj]) total += scene.objects[obj].mesh.positions.size();
  if (total > kMaxElements) throw InputError(scene.source, "", "too many vertices to bake (" + std::to_string(total) + ")");
  out.elements.reserve(total);
  for (uint32_t obj = 0; obj < scene.objects.size(); ++obj) {
    const TriangleMesh& mesh = scene.objects[obj].mesh;
    out.first_of_object.push_back(out.elements.size());
    if (!out.baked_object[obj]) continue;
    const std::vector<Vec3> normals = vertex_normals(mesh);
    std::vector<uint32_t> some_triangle(mesh.positions.size(), 0);
    std::vector<Vec3> ring_centroid(mesh.positions.size(), Vec3{0, 0, 0});
    std::vector<uint32_t> ring_size(mesh.positions.size(), 0);
    for (size_t i = 0; i < mesh.indices.size(); ++i) {
      const size_t t = i / 3;
      some_triangle[mesh.indices[i]] = static_cast<uint32_t>(t);
      ring_centroid[mesh.indices[i]] += (mesh.positions[mesh.indices[3 * t]] + mesh.positions[mesh.indices[3 * t + 1]] +
                                         mesh.positions[mesh.indices[3 * t + 2]]) *
                                        (1.0f / 3.0f);
      ++ring_size[mesh.indices[i]];
    }
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
      BakeElement e;
      e.object = obj;
      e.triangle = some_triangle[v];
      e.position = mesh.positions[v];
      e.origin = ring_size[v] ? nudge(e.position, ring_centroid[v] * (1.0f / ring_size[v])) : e.position;
      e.normal = normals[v];
      // A vertex has no surface of its own: its hemisphere is the normal's.
      e.geometric_normal = normals[v];
      e.usable = dot(normals[v], normals[v]) > 0;
      if (!e.usable) ++out.unusable;
      out.elements.push_back(e);
    }
  }
}

void add_patches(const Scene& scene, float patch_size, BakeElements& out) {
  // Count first, so an enormous subdivision is refused before anything is allocated.
  size_t total = 0;
  out.subdivision.resize(scene.objects.size());
  for (uint32_t obj = 0; obj < scene.objects.size(); ++obj) {
    const TriangleMesh& mesh = scene.objects[obj].mesh;
    auto& levels = out.subdivision[obj];
    if (!out.baked_object[obj]) continue;
    levels.resize(mesh.triangle_count());
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
      const Vec3 a = mesh.positions[mesh.indices[3 * t]], b = mesh.positions[mesh.indices[3 * t + 1]],
                 c = mesh.positions[mesh.indices[3 * t + 2]];
      const float longest = std::max({length(b - a), length(c - b), length(a - c)});
      const double n = std::max(1.0, std::ceil(double(longest) / patch_size));
      if (n * n > double(kMaxElements)) throw InputError("", "--patch-size", "too small: a triangle would need more than 2^28 patches");
      levels[t] = static_cast<uint32_t>(n);
      total += size_t(n) * size_t(n);
      if (total > kMaxElements)
        throw InputError("", "--patch-size", "too small: more than 2^28 patches (" + std::to_string(total) + " so far)");
    }
  }
  out.elements.reserve(total);
  for (uint32_t obj = 0; obj < scene.objects.size(); ++obj) {
    const TriangleMesh& mesh = scene.objects[obj].mesh;
    out.first_of_object.push_back(out.elements.size());
    out.first_patch.emplace_back();
    if (!out.baked_object[obj]) continue;
    const std::vector<Vec3> normals = mesh.normals.empty() ? std::vector<Vec3>{} : vertex_normals(mesh);
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
      const uint32_t n = out.subdivision[obj][t];
      out.first_patch.back().push_back(out.elements.size());
      const Vec3 ng = triangle_normal(mesh, t);
      const float triangle_area = static_cast<float>(mesh.triangle_area(t));
      const float inv = 1.0f / static_cast<float>(n);
      // n * n congruent sub-triangles on the barycentric grid: rows of upright triangles and, between
      // them, inverted ones.
      const auto add = [&](Vec2 c0, Vec2 c1, Vec2 c2) {
        BakeElement e;
        e.object = obj;
        e.triangle = static_cast<uint32_t>(t);
        e.corner[0] = c0, e.corner[1] = c1, e.corner[2] = c2;
        const Vec2 centre = (c0 + c1 + c2) * (1.0f / 3.0f);
        e.position = point_on(mesh, t, centre.x, centre.y);
        e.origin = e.position;  // rays start inside the patch, never on its border
        e.geometric_normal = ng;
        e.normal = normals.empty() ? ng : shading_normal(mesh, normals, t, centre.x, centre.y, ng);
        e.area = triangle_area * inv * inv;
        out.elements.push_back(e);
      };
      for (uint32_t i = 0; i < n; ++i) {
        for (uint32_t j = 0; i + j < n; ++j) {
          const Vec2 base{i * inv, j * inv};
          add(base, {base.x + inv, base.y}, {base.x, base.y + inv});
          if (i + j + 1 < n) add({base.x + inv, base.y}, {base.x + inv, base.y + inv}, {base.x, base.y + inv});
        }
      }
    }
  }
}

void add_texels(const Scene& scene, const BakeSettings& settings, Warnings& warnings, BakeElements& out) {
  // The atlas holds the baked objects only: lay it out for a scene of just those, then map the
  // object indices back.
  Scene selected;
  selected.source = scene.source;
  std::vector<uint32_t> original;
  for (uint32_t obj = 0; obj < scene.objects.size(); ++obj) {
    if (!out.baked_object[obj]) continue;
    selected.objects.push_back(scene.objects[obj]);
    original.push_back(obj);
  }
  LightmapAtlas atlas = build_atlas(selected, settings.atlas, warnings);
  out.texels = rasterize_atlas(selected, atlas);
  for (LightmapTexel& t : out.texels) t.object = original[t.object];
  out.atlas = atlas;
  out.atlas.corner_uvs.assign(scene.objects.size(), {});
  for (size_t k = 0; k < original.size(); ++k) out.atlas.corner_uvs[original[k]] = std::move(atlas.corner_uvs[k]);
  out.elements.reserve(out.texels.size());
  std::vector<std::vector<Vec3>> normals(scene.objects.size());
  for (uint32_t obj = 0; obj < scene.objects.size(); ++obj)
    if (!scene.objects[obj].mesh.normals.empty()) normals[obj] = vertex_normals(scene.objects[obj].mesh);
  for (const LightmapTexel& texel : out.texels) {
    const TriangleMesh& mesh = scene.objects[texel.object].mesh;
    BakeElement e;
    e.object = texel.object;
    e.triangle = texel.triangle;
    e.position = point_on(mesh, texel.triangle, texel.b1, texel.b2);
    e.origin = texel.centre_covered ? e.position : nudge(e.position, point_on(mesh, texel.triangle, 1.0f / 3, 1.0f / 3));
    e.geometric_normal = triangle_normal(mesh, texel.triangle);
    e.normal = normals[texel.object].empty()
                   ? e.geometric_normal
                   : shading_normal(mesh, normals[texel.object], texel.triangle, texel.b1, texel.b2, e.geometric_normal);
    out.elements.push_back(e);
  }
}

}  // namespace

std::vector<Vec3> vertex_normals(const TriangleMesh& mesh) {
  std::vector<Vec3> normals(mesh.positions.size(), Vec3{0, 0, 0});
  if (!mesh.normals.empty()) {
    normals = mesh.normals;
  } else {
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
      const uint32_t idx[3] = {mesh.indices[3 * t], mesh.indices[3 * t + 1], mesh.indices[3 * t + 2]};
      const Vec3 n = triangle_normal(mesh, t);
      for (int k = 0; k < 3; ++k) {
        // Weighted by the corner's angle, so a vertex's normal does not depend on how the faces
        // around it happen to be split into triangles.
        const Vec3 e1 = mesh.positions[idx[(k + 1) % 3]] - mesh.positions[idx[k]];
        const Vec3 e2 = mesh.positions[idx[(k + 2) % 3]] - mesh.positions[idx[k]];
        const float l1 = length(e1), l2 = length(e2);
        if (!(l1 > 0 && l2 > 0)) continue;
        const float angle = std::acos(std::clamp(dot(e1, e2) / (l1 * l2), -1.0f, 1.0f));
        normals[idx[k]] += n * angle;
      }
    }
  }
  for (Vec3& n : normals) {
    const float len = length(n);
    n = len > 0 && std::isfinite(len) ? n / len : Vec3{0, 0, 0};
  }
  return normals;
}

BakeElements make_bake_elements(const Scene& scene, const BakeSettings& settings, Warnings& warnings) {
  BakeElements out;
  out.target = settings.target;
  out.baked_object.assign(scene.objects.size(), settings.objects.empty() ? 1 : 0);
  for (const std::string& name : settings.objects) {
    bool found = false;
    for (size_t obj = 0; obj < scene.objects.size(); ++obj) {
      if (scene.objects[obj].name == name) out.baked_object[obj] = 1, found = true;
    }
    if (!found) {
      std::string names;
      for (const SceneObject& o : scene.objects) names += (names.empty() ? "" : ", ") + o.name;
      throw InputError(scene.source, "--objects", "no object named '" + name + "' (the scene has: " + names + ")");
    }
  }
  switch (settings.target) {
    case BakeTarget::Vertex: add_vertices(scene, out); break;
    case BakeTarget::Patch:
      if (!(settings.patch_size > 0)) throw InputError("", "--patch-size", "must be positive");
      add_patches(scene, settings.patch_size, out);
      break;
    case BakeTarget::Atlas: add_texels(scene, settings, warnings, out); break;
  }
  if (out.unusable > 0)
    warnings.add("vertices without a normal (used by no triangle) baked as 0", scene.source, out.unusable);
  return out;
}

std::vector<uint32_t> patch_ray_budget(const BakeElements& elements, uint32_t rays) {
  const size_t n = elements.elements.size();
  std::vector<uint32_t> budget(n, rays);
  double total_area = 0;
  for (const BakeElement& e : elements.elements) total_area += e.area;
  if (n == 0 || !(total_area > 0)) return budget;
  // Error diffusion in element order: each patch gets its share of the total, rounded so the
  // running sum never drifts by more than one ray.
  const double per_area = double(rays) * double(n) / total_area;
  double wanted = 0;
  uint64_t given = 0;
  for (size_t i = 0; i < n; ++i) {
    wanted += elements.elements[i].area * per_area;
    const double target = std::floor(wanted + 0.5);
    const uint64_t r = target > double(given) ? uint64_t(target) - given : 0;
    budget[i] = static_cast<uint32_t>(std::clamp<uint64_t>(r, 1, uint64_t(rays) * 64));
    given += budget[i];
  }
  return budget;
}

}  // namespace obscura
