// The scene's meshes carrying the baked values, in the shape the exporters write.
#include <cstring>
#include <unordered_map>

#include "bake/bake_export.h"

namespace obscura {

namespace {

template <typename T>
T on_triangle(const std::vector<T>& corners, const std::vector<uint32_t>& indices, size_t t, Vec2 b) {
  return corners[indices[3 * t]] * (1 - b.x - b.y) + corners[indices[3 * t + 1]] * b.x +
         corners[indices[3 * t + 2]] * b.y;
}

void vertex_target(const TriangleMesh& mesh, size_t first, const BakeElements& elements, const BakeValues& values,
                   BakedMesh& out) {
  out.positions = mesh.positions;
  out.uvs = mesh.uvs;
  out.indices = mesh.indices;
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    out.normals.push_back(elements.elements[first + v].normal);
    out.obscurance.push_back(values.obscurance[first + v]);
    if (!values.ao.empty()) out.ao.push_back(values.ao[first + v]);
    if (!values.ambient.empty()) out.ambient.push_back(values.ambient[first + v]);
  }
}

void patch_target(const TriangleMesh& mesh, size_t first, size_t last, const BakeElements& elements,
                  const BakeValues& values, BakedMesh& out) {
  // Every patch gets its own three corners, so its value shows flat, as it was baked; the texture
  // coordinates are the triangle's at those corners.
  for (size_t i = first; i < last; ++i) {
    const BakeElement& e = elements.elements[i];
    for (int k = 0; k < 3; ++k) {
      out.indices.push_back(static_cast<uint32_t>(out.positions.size()));
      out.positions.push_back(on_triangle(mesh.positions, mesh.indices, e.triangle, e.corner[k]));
      if (!mesh.uvs.empty()) out.uvs.push_back(on_triangle(mesh.uvs, mesh.indices, e.triangle, e.corner[k]));
      out.normals.push_back(e.geometric_normal);
      out.obscurance.push_back(values.obscurance[i]);
      if (!values.ao.empty()) out.ao.push_back(values.ao[i]);
      if (!values.ambient.empty()) out.ambient.push_back(values.ambient[i]);
    }
  }
}

void atlas_target(const TriangleMesh& mesh, const std::vector<Vec2>& corner_uvs, BakedMesh& out) {
  // A vertex is split wherever the atlas gives it different lightmap coordinates (chart seams).
  const std::vector<Vec3> normals = mesh.normals;
  std::unordered_map<uint64_t, std::vector<std::pair<Vec2, uint32_t>>> seen;
  for (size_t i = 0; i < mesh.indices.size(); ++i) {
    const uint32_t v = mesh.indices[i];
    const Vec2 uv = corner_uvs[i];
    auto& candidates = seen[v];
    uint32_t index = UINT32_MAX;
    for (const auto& [c, id] : candidates)
      if (std::memcmp(&c, &uv, sizeof uv) == 0) index = id;
    if (index == UINT32_MAX) {
      index = static_cast<uint32_t>(out.positions.size());
      candidates.emplace_back(uv, index);
      out.positions.push_back(mesh.positions[v]);
      if (!normals.empty()) out.normals.push_back(normals[v]);
      if (!mesh.uvs.empty()) out.uvs.push_back(mesh.uvs[v]);
      out.lightmap_uvs.push_back(uv);
    }
    out.indices.push_back(index);
  }
}

}  // namespace

std::vector<BakedMesh> baked_meshes(const Scene& scene, const BakeElements& elements, const BakeValues& values) {
  std::vector<BakedMesh> meshes;
  for (size_t obj = 0; obj < scene.objects.size(); ++obj) {
    const SceneObject& object = scene.objects[obj];
    if (!elements.baked_object[obj]) continue;  // not baked: nothing to carry
    BakedMesh out;
    out.name = object.name;
    out.material = object.material;
    switch (elements.target) {
      case BakeTarget::Vertex: vertex_target(object.mesh, elements.first_of_object[obj], elements, values, out); break;
      case BakeTarget::Patch: {
        const size_t last = obj + 1 < elements.first_of_object.size() ? elements.first_of_object[obj + 1]
                                                                      : elements.elements.size();
        patch_target(object.mesh, elements.first_of_object[obj], last, elements, values, out);
        break;
      }
      case BakeTarget::Atlas: atlas_target(object.mesh, elements.atlas.corner_uvs[obj], out); break;
    }
    meshes.push_back(std::move(out));
  }
  return meshes;
}

}  // namespace obscura
