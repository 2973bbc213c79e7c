// PLY with per-vertex colours: opens in Blender, MeshLab and CloudCompare.
#include <cstring>

#include "bake/bake_export.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "image/tone_map.h"

namespace obscura {

namespace {
template <typename T>
void put(std::string& out, T v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);  // x86 and ARM: little-endian already
}
}  // namespace

void write_bake_ply(const std::string& path, const std::vector<BakedMesh>& meshes) {
  size_t vertices = 0, faces = 0;
  // An ao property only when AO was baked: a column of zeros would read as "fully occluded".
  bool ao = false;
  for (const BakedMesh& m : meshes) ao = ao || !m.ao.empty();
  // The local IA (--ambient local) as ia_r/g/b: the vertex's indirect light is R x IA x W.
  bool ambient = false;
  for (const BakedMesh& m : meshes) ambient = ambient || !m.ambient.empty();
  for (const BakedMesh& m : meshes) {
    if (m.obscurance.size() != m.positions.size())
      throw InputError(path, "", "PLY holds per-vertex values: bake --target vertex or patch (atlases go to .glb)");
    vertices += m.positions.size();
    faces += m.indices.size() / 3;
  }
  if (vertices > UINT32_MAX) throw InputError(path, "", "too many vertices for a PLY file");
  std::string out = "ply\nformat binary_little_endian 1.0\n"
                    "comment obscura bake: red/green/blue are sRGB of the obscurance W, obscurance_r/g/b linear W\n"
                    "element vertex " +
                    std::to_string(vertices) + "\n";
  for (const char* p : {"x", "y", "z", "nx", "ny", "nz"}) out += std::string("property float ") + p + "\n";
  out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  for (const char* p : {"obscurance_r", "obscurance_g", "obscurance_b"})
    out += std::string("property float ") + p + "\n";
  if (ao) out += "property float ao\n";
  if (ambient)
    for (const char* p : {"ia_r", "ia_g", "ia_b"}) out += std::string("property float ") + p + "\n";
  out += "element face " + std::to_string(faces) + "\nproperty list uchar uint vertex_indices\nend_header\n";
  for (const BakedMesh& m : meshes) {
    for (size_t v = 0; v < m.positions.size(); ++v) {
      const Vec3 p = m.positions[v], n = m.normals.empty() ? Vec3{0, 0, 0} : m.normals[v];
      const Rgb w = m.obscurance[v];
      for (float f : {p.x, p.y, p.z, n.x, n.y, n.z}) put(out, f);
      for (int c = 0; c < 3; ++c) put(out, to_srgb8(w[c]));
      for (float f : {w.r, w.g, w.b}) put(out, f);
      if (ao) put(out, m.ao.empty() ? 0.0f : m.ao[v]);
      if (ambient) {
        const Rgb ia = m.ambient.empty() ? Rgb(0.0f) : m.ambient[v];
        for (float f : {ia.r, ia.g, ia.b}) put(out, f);
      }
    }
  }
  uint32_t base = 0;
  for (const BakedMesh& m : meshes) {
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
      put(out, uint8_t(3));
      for (int k = 0; k < 3; ++k) put(out, uint32_t(base + m.indices[t + k]));
    }
    base += static_cast<uint32_t>(m.positions.size());
  }
  write_file_atomically(path, out);
}

}  // namespace obscura
