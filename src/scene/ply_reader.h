// PLY files (Turk's polygon format: ascii, binary little and big endian), read by our own parser so
// that no damaged or lying file reaches a third-party reader. The header is validated completely
// before any data is read, and every declared count is checked against the bytes that follow it,
// so memory stays within a small multiple of the file's size and a 250-byte file declaring 10^9
// vertices is refused at once.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/warnings.h"
#include "geometry/triangle_mesh.h"

namespace obscura {

struct PlyMesh {
  // Positions, and normals (nx ny nz) and texture coordinates (u v, s t, texture_u texture_v or
  // per-face `texcoord` lists) when the file has them; polygons are split into triangle fans and
  // triangle strips (element `tristrips`) into triangles. Indices are as written: out-of-range ones
  // are left for clean_mesh to skip.
  TriangleMesh mesh;
  std::string texture_file;  // `comment TextureFile NAME` (MeshLab's convention), relative to the file
};

// Parses a whole PLY file held in `bytes`; `name` is the file named in errors and warnings.
// Throws InputError(name, "line N" or "byte N", ...) for a damaged header, a declared size the
// data cannot hold, unreadable values or missing x/y/z or vertex_indices properties. Faces of
// fewer than 3 vertices and elements other than vertex, face and tristrips are skipped with a
// warning in `warnings`.
PlyMesh parse_ply(std::string_view bytes, const std::string& name, Warnings& warnings);

}  // namespace obscura
