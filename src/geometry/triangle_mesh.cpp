#include "geometry/triangle_mesh.h"

#include <cmath>

namespace obscura {

Bounds3 TriangleMesh::bounds() const {
  Bounds3 b;
  for (Vec3 p : positions) b.extend(p);
  return b;
}

double TriangleMesh::triangle_area(size_t tri) const {
  const Vec3 a = positions[indices[3 * tri]], b = positions[indices[3 * tri + 1]], c = positions[indices[3 * tri + 2]];
  return 0.5 * length(cross(b - a, c - a));
}

double TriangleMesh::area() const {
  double sum = 0;
  for (size_t t = 0; t < triangle_count(); ++t) sum += triangle_area(t);
  return sum;
}

void TriangleMesh::apply(const Transform& t) {
  for (Vec3& p : positions) p = t.point(p);
  for (Vec3& n : normals) n = t.normal(n);
  if (t.flips_orientation())
    for (size_t i = 0; i + 2 < indices.size(); i += 3) std::swap(indices[i + 1], indices[i + 2]);
}

void TriangleMesh::append(const TriangleMesh& other) {
  const bool keep_normals = (positions.empty() || !normals.empty()) && !other.normals.empty();
  const bool keep_uvs = (positions.empty() || !uvs.empty()) && !other.uvs.empty();
  const bool keep_lightmap_uvs = (positions.empty() || !lightmap_uvs.empty()) && !other.lightmap_uvs.empty();
  const uint32_t base = static_cast<uint32_t>(positions.size());
  positions.insert(positions.end(), other.positions.begin(), other.positions.end());
  if (keep_normals) normals.insert(normals.end(), other.normals.begin(), other.normals.end());
  else normals.clear();
  if (keep_uvs) uvs.insert(uvs.end(), other.uvs.begin(), other.uvs.end());
  else uvs.clear();
  if (keep_lightmap_uvs) lightmap_uvs.insert(lightmap_uvs.end(), other.lightmap_uvs.begin(), other.lightmap_uvs.end());
  else lightmap_uvs.clear();
  for (uint32_t i : other.indices) indices.push_back(base + i);
}

size_t clean_mesh(TriangleMesh& mesh, const std::string& source, Warnings& warnings) {
  const size_t n = mesh.positions.size();
  if (!mesh.normals.empty() && mesh.normals.size() != n) mesh.normals.clear();
  if (!mesh.uvs.empty() && mesh.uvs.size() != n) mesh.uvs.clear();
  if (!mesh.lightmap_uvs.empty() && mesh.lightmap_uvs.size() != n) mesh.lightmap_uvs.clear();
  for (Vec3& nn : mesh.normals) {
    if (!is_finite(nn) || dot(nn, nn) == 0) {
      warnings.add("meshes with invalid normals (recomputed flat)", source);
      mesh.normals.clear();
      break;
    }
    nn = normalize(nn);
  }
  for (Vec2 uv : mesh.uvs) {
    if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) {
      warnings.add("meshes with non-finite texture coordinates (dropped)", source);
      mesh.uvs.clear();
      break;
    }
  }
  for (Vec2 uv : mesh.lightmap_uvs) {
    if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) {
      warnings.add("meshes with non-finite lightmap coordinates (dropped)", source);
      mesh.lightmap_uvs.clear();
      break;
    }
  }
  std::vector<uint32_t> kept;
  kept.reserve(mesh.indices.size());
  size_t bad_index = 0, non_finite = 0, degenerate = 0;
  std::string first_bad, first_nan, first_degenerate;
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const uint32_t i0 = mesh.indices[t], i1 = mesh.indices[t + 1], i2 = mesh.indices[t + 2];
    const std::string where = source + " triangle " + std::to_string(t / 3);
    if (i0 >= n || i1 >= n || i2 >= n) {
      if (bad_index++ == 0) first_bad = where;
      continue;
    }
    const Vec3 a = mesh.positions[i0], b = mesh.positions[i1], c = mesh.positions[i2];
    if (!is_finite(a) || !is_finite(b) || !is_finite(c)) {
      if (non_finite++ == 0) first_nan = where;
      continue;
    }
    const Vec3 cr = cross(b - a, c - a);
    const float area2 = length(cr);
    // Relative test: an area tiny against the squared edge lengths has no usable normal.
    const float scale = std::max(dot(b - a, b - a), std::max(dot(c - a, c - a), dot(c - b, c - b)));
    if (!(area2 > 1e-7f * scale) || !std::isfinite(area2)) {
      if (degenerate++ == 0) first_degenerate = where;
      continue;
    }
    kept.insert(kept.end(), {i0, i1, i2});
  }
  if (mesh.indices.size() % 3 != 0) {
    ++bad_index;
    if (first_bad.empty()) first_bad = source + " (index count not a multiple of 3)";
  }
  if (bad_index) warnings.add("triangles with out-of-range vertex indices skipped", first_bad, bad_index);
  if (non_finite) warnings.add("triangles with NaN/Inf vertices skipped", first_nan, non_finite);
  if (degenerate) warnings.add("degenerate (zero-area) triangles skipped", first_degenerate, degenerate);
  const size_t removed = mesh.indices.size() / 3 - kept.size() / 3;
  mesh.indices = std::move(kept);
  return removed;
}

}  // namespace obscura
