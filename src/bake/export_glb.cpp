// glTF 2.0 binary (.glb) writer for baked meshes: a JSON chunk describing nodes, meshes,
// materials and accessors, and one binary chunk holding the vertex data and PNG images.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "bake/bake_export.h"
#include "core/atomic_file.h"
#include "core/error.h"

namespace obscura {

namespace {

constexpr int kFloat = 5126, kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

class GlbBuilder {
 public:
  // Appends `bytes` to the binary chunk (4-byte aligned) and returns the bufferView index.
  int add_view(const void* data, size_t size, int target) {
    while (bin_.size() % 4) bin_.push_back(0);
    nlohmann::json view = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", size}};
    if (target) view["target"] = target;
    bin_.insert(bin_.end(), static_cast<const uint8_t*>(data), static_cast<const uint8_t*>(data) + size);
    views_.push_back(view);
    return static_cast<int>(views_.size() - 1);
  }
  int add_accessor(const std::vector<float>& data, int components, const char* type, bool bounds) {
    const int view = add_view(data.data(), data.size() * sizeof(float), kArrayBuffer);
    nlohmann::json a = {{"bufferView", view}, {"componentType", kFloat}, {"count", data.size() / components},
                        {"type", type}};
    if (bounds) {  // POSITION needs min and max
      std::vector<float> lo(components, INFINITY), hi(components, -INFINITY);
      for (size_t i = 0; i < data.size(); ++i) {
        lo[i % components] = std::min(lo[i % components], data[i]);
        hi[i % components] = std::max(hi[i % components], data[i]);
      }
      a["min"] = lo;
      a["max"] = hi;
    }
    accessors_.push_back(a);
    return static_cast<int>(accessors_.size() - 1);
  }
  int add_indices(const std::vector<uint32_t>& indices) {
    const int view = add_view(indices.data(), indices.size() * sizeof(uint32_t), kElementArrayBuffer);
    accessors_.push_back({{"bufferView", view}, {"componentType", kUnsignedInt}, {"count", indices.size()},
                          {"type", "SCALAR"}});
    return static_cast<int>(accessors_.size() - 1);
  }
  std::string finish(nlohmann::json document) {
    while (bin_.size() % 4) bin_.push_back(0);
    document["accessors"] = accessors_;
    document["bufferViews"] = views_;
    document["buffers"] = nlohmann::json::array({{{"byteLength", bin_.size()}}});
    std::string text = document.dump();
    while (text.size() % 4) text += ' ';
    std::string out;
    const auto put32 = [&out](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
    const uint64_t total = 12 + 8 + text.size() + 8 + bin_.size();
    if (total > UINT32_MAX) throw InputError("", "", "the result exceeds glTF's 4 GB limit");
    put32(0x46546C67);  // "glTF"
    put32(2);
    put32(static_cast<uint32_t>(total));
    put32(static_cast<uint32_t>(text.size()));
    put32(0x4E4F534A);  // JSON
    out += text;
    put32(static_cast<uint32_t>(bin_.size()));
    put32(0x004E4942);  // BIN
    out.append(reinterpret_cast<const char*>(bin_.data()), bin_.size());
    return out;
  }

 private:
  std::vector<uint8_t> bin_;
  nlohmann::json views_ = nlohmann::json::array(), accessors_ = nlohmann::json::array();
};

float unit(float v) { return v > 0 ? std::min(v, 1.0f) : 0.0f; }

}  // namespace

void write_bake_glb(const std::string& path, const Scene& scene, const std::vector<BakedMesh>& meshes,
                    const GlbLightmap* lightmap) {
  GlbBuilder glb;
  nlohmann::json document = {{"asset", {{"version", "2.0"}, {"generator", "obscura bake"}}}, {"scene", 0}};
  nlohmann::json nodes = nlohmann::json::array(), gltf_meshes = nlohmann::json::array();

  int occlusion_texture = -1, lightmap_texture = -1;
  if (lightmap) {
    const int occlusion_view = glb.add_view(lightmap->occlusion_png.data(), lightmap->occlusion_png.size(), 0);
    const int obscurance_view = glb.add_view(lightmap->obscurance_png.data(), lightmap->obscurance_png.size(), 0);
    document["images"] = {{{"bufferView", occlusion_view}, {"mimeType", "image/png"}, {"name", "occlusion"}},
                          {{"bufferView", obscurance_view}, {"mimeType", "image/png"}, {"name", "obscurance"}}};
    // Lightmaps are never tiled: clamp, so bilinear filtering at the border stays inside.
    document["samplers"] = {{{"magFilter", 9729}, {"minFilter", 9729}, {"wrapS", 33071}, {"wrapT", 33071}}};
    document["textures"] = {{{"source", 0}, {"sampler", 0}}, {{"source", 1}, {"sampler", 0}}};
    occlusion_texture = 0;
    lightmap_texture = 1;
  }

  nlohmann::json materials = nlohmann::json::array();
  for (const Material& m : scene.materials) {
    const Rgb base = m.color * m.diffuse;
    nlohmann::json mat = {{"name", m.name.empty() ? "material" : m.name},
                          {"pbrMetallicRoughness",
                           {{"baseColorFactor", {unit(base.r), unit(base.g), unit(base.b), 1.0}},
                            {"metallicFactor", 0.0},
                            {"roughnessFactor", 1.0}}},
                          {"doubleSided", m.two_sided}};
    if (m.emission.max_component() > 0)
      mat["emissiveFactor"] = {unit(m.emission.r), unit(m.emission.g), unit(m.emission.b)};
    if (lightmap) {
      mat["occlusionTexture"] = {{"index", occlusion_texture}, {"texCoord", 1}};
      // glTF has no lightmap slot: the RGB obscurance map is named here for engines that use it.
      mat["extras"] = {{"obscura_lightmap", {{"index", lightmap_texture}, {"texCoord", 1}}}};
    }
    materials.push_back(mat);
  }
  if (materials.empty()) materials.push_back({{"name", "default"}});

  for (const BakedMesh& m : meshes) {
    if (m.indices.empty()) continue;
    std::vector<float> buffer;
    nlohmann::json attributes;
    buffer.reserve(m.positions.size() * 3);
    for (Vec3 p : m.positions) buffer.insert(buffer.end(), {p.x, p.y, p.z});
    attributes["POSITION"] = glb.add_accessor(buffer, 3, "VEC3", true);
    if (!m.normals.empty()) {
      buffer.clear();
      for (Vec3 n : m.normals) {
        const float len = length(n);
        // glTF requires unit normals; a vertex without one (used by no triangle) gets any.
        if (len > 0 && std::isfinite(len)) n = n / len;
        else n = {0, 0, 1};
        buffer.insert(buffer.end(), {n.x, n.y, n.z});
      }
      attributes["NORMAL"] = glb.add_accessor(buffer, 3, "VEC3", false);
    }
    if (!m.obscurance.empty()) {
      buffer.clear();
      for (Rgb c : m.obscurance) buffer.insert(buffer.end(), {unit(c.r), unit(c.g), unit(c.b)});
      attributes["COLOR_0"] = glb.add_accessor(buffer, 3, "VEC3", false);
    }
    // glTF puts the uv origin at the image's top left: v flips.
    if (!m.uvs.empty()) {
      buffer.clear();
      for (Vec2 uv : m.uvs) buffer.insert(buffer.end(), {uv.x, 1.0f - uv.y});
      attributes["TEXCOORD_0"] = glb.add_accessor(buffer, 2, "VEC2", false);
    }
    if (!m.lightmap_uvs.empty()) {
      if (m.uvs.empty()) {  // TEXCOORD_1 needs a TEXCOORD_0 before it: repeat the lightmap's
        buffer.clear();
        for (Vec2 uv : m.lightmap_uvs) buffer.insert(buffer.end(), {uv.x, 1.0f - uv.y});
        attributes["TEXCOORD_0"] = glb.add_accessor(buffer, 2, "VEC2", false);
      }
      buffer.clear();
      for (Vec2 uv : m.lightmap_uvs) buffer.insert(buffer.end(), {uv.x, 1.0f - uv.y});
      attributes["TEXCOORD_1"] = glb.add_accessor(buffer, 2, "VEC2", false);
    }
    const int indices = glb.add_indices(m.indices);
    const uint32_t material = m.material < scene.materials.size() ? m.material : 0;
    gltf_meshes.push_back({{"name", m.name},
                           {"primitives", {{{"attributes", attributes}, {"indices", indices}, {"material", material},
                                            {"mode", 4}}}}});
    nodes.push_back({{"name", m.name}, {"mesh", gltf_meshes.size() - 1}});
  }
  nlohmann::json scene_nodes = nlohmann::json::array();
  for (size_t i = 0; i < nodes.size(); ++i) scene_nodes.push_back(i);
  document["nodes"] = nodes;
  document["meshes"] = gltf_meshes;
  document["materials"] = materials;
  document["scenes"] = {{{"nodes", scene_nodes}}};
  std::string bytes;
  try {
    bytes = glb.finish(document);
  } catch (const InputError& e) {
    throw InputError(path, "", e.what());
  }
  write_file_atomically(path, bytes);
}

}  // namespace obscura
