// Indexed triangle mesh in world space, one material per mesh (importers split by material).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/bounds.h"
#include "core/transform.h"
#include "core/vec.h"
#include "core/warnings.h"

namespace obscura {

struct TriangleMesh {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;  // per vertex shading normals; empty = flat (geometric) shading
  std::vector<Vec2> uvs;      // per vertex texture coordinates; empty = none
  std::vector<Vec2> lightmap_uvs;  // per vertex second UV set (glTF TEXCOORD_1), for baking; empty = none
  std::vector<uint32_t> indices;  // three per triangle, counter-clockwise seen from the front

  size_t triangle_count() const { return indices.size() / 3; }
  Bounds3 bounds() const;
  double area() const;
  double triangle_area(size_t tri) const;
  void apply(const Transform& t);
  // Appends `other`'s vertices and triangles (attributes kept only when both have them).
  void append(const TriangleMesh& other);
};

// Removes what cannot be rendered: triangles with out-of-range indices, non-finite vertex
// positions, or zero area; non-finite normals and uvs are dropped for the whole mesh. Problems are
// counted into `warnings` once per category, naming `source` (file and mesh name) in the example.
// Returns the number of triangles removed.
size_t clean_mesh(TriangleMesh& mesh, const std::string& source, Warnings& warnings);

}  // namespace obscura
