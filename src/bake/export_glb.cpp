// glTF 2.0 binary (.glb) writer for baked meshes: a JSON chunk describing nodes, meshes,
// materials and accessors, and one binary chunk holding the vertex data and PNG images.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>

#include "bake/bake_export.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "image/image_io.h"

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
  // `target` 0 for data no vertex shader reads (animation keys, sparse parts).
  int add_accessor(const std::vector<float>& data, int components, const char* type, bool bounds,
                   int target = kArrayBuffer) {
    const int view = add_view(data.data(), data.size() * sizeof(float), target);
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
  // `count` elements of `components` floats, zero but at `indices` (ascending), which hold
  // `values`: glTF's sparse accessor, without a base view (zeros) and without parts when empty.
  int add_sparse_accessor(size_t count, const std::vector<uint32_t>& indices, const std::vector<float>& values,
                          const char* type) {
    nlohmann::json a = {{"componentType", kFloat}, {"count", count}, {"type", type}};
    if (!indices.empty()) {
      const int index_view = add_view(indices.data(), indices.size() * sizeof(uint32_t), 0);
      const int value_view = add_view(values.data(), values.size() * sizeof(float), 0);
      a["sparse"] = {{"count", indices.size()},
                     {"indices", {{"bufferView", index_view}, {"componentType", kUnsignedInt}}},
                     {"values", {{"bufferView", value_view}}}};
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

constexpr int kLinear = 9729, kRepeat = 10497, kClampToEdge = 33071;

// A material's base colour image for glTF: its colour texture (or white) with, for cut-out and
// blended materials, the coverage texture's alpha, which glTF keeps in the same image. The
// coverage is sampled at the colour texels' centres when the two textures differ in size.
Texture base_color_image(const Material& m) {
  const bool coverage = m.is_alpha_cut() && m.alpha_texture;
  const Texture* colour = m.color_texture.get();
  if (!coverage || m.alpha_texture.get() == colour) return *colour;
  const Texture& alpha = *m.alpha_texture;
  const int w = colour ? colour->width() : alpha.width(), h = colour ? colour->height() : alpha.height();
  std::vector<Rgb> texels = colour ? colour->texels() : std::vector<Rgb>(size_t(w) * h, Rgb(1.0f));
  std::vector<float> a(size_t(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) a[size_t(y) * w + x] = alpha.alpha({(x + 0.5f) / w, 1 - (y + 0.5f) / h});
  return Texture(w, h, std::move(texels), std::move(a));
}

// The glTF material of `m`: what the renderer sees of its diffuse lobe (base colour = colour x
// diffuse fraction, times the texture), its coverage, sides and emission. Mirrors and glass have
// no lobe here.
nlohmann::json gltf_material(const Material& m, int base_texture) {
  const Rgb base = m.color * m.diffuse;
  const float alpha = m.is_alpha_cut() ? unit(m.alpha_factor) : 1.0f;
  nlohmann::json pbr = {{"baseColorFactor", {unit(base.r), unit(base.g), unit(base.b), alpha}},
                        {"metallicFactor", 0.0},
                        {"roughnessFactor", 1.0}};
  if (base_texture >= 0) pbr["baseColorTexture"] = {{"index", base_texture}, {"texCoord", 0}};
  nlohmann::json mat = {
      {"name", m.name.empty() ? "material" : m.name}, {"pbrMetallicRoughness", pbr}, {"doubleSided", m.two_sided}};
  if (m.is_alpha_cut()) {
    if (m.alpha_mode == Material::AlphaMode::kBlend) {
      mat["alphaMode"] = "BLEND";
    } else {
      mat["alphaMode"] = "MASK";
      mat["alphaCutoff"] = m.alpha_cutoff;
    }
  }
  if (m.emission.max_component() > 0)
    mat["emissiveFactor"] = {unit(m.emission.r), unit(m.emission.g), unit(m.emission.b)};
  return mat;
}

std::string rgb_text(Rgb c) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.6g, %.6g, %.6g)", c.r, c.g, c.b);
  return text;
}

// glTF's node channels: translation, rotation (x, y, z, w), scale of an affine transform without
// shear. Throws InputError for shear or a singular transform.
struct Trs {
  Vec3 translation;
  std::array<float, 4> rotation{0, 0, 0, 1};
  Vec3 scale{1, 1, 1};
};

Trs decompose(const Transform& m) {
  Trs out;
  out.translation = {m.at(0, 3), m.at(1, 3), m.at(2, 3)};
  Vec3 c[3];
  for (int j = 0; j < 3; ++j) c[j] = {m.at(0, j), m.at(1, j), m.at(2, j)};
  float s[3];
  for (int j = 0; j < 3; ++j) {
    s[j] = length(c[j]);
    if (!(s[j] > 0) || !std::isfinite(s[j])) throw InputError("", "", "a moving object's transform is singular");
    c[j] = c[j] / s[j];
  }
  if (dot(c[0], cross(c[1], c[2])) < 0) s[0] = -s[0], c[0] = -c[0];  // a mirror: negative scale
  constexpr float kShear = 1e-4f;
  if (std::abs(dot(c[0], c[1])) > kShear || std::abs(dot(c[0], c[2])) > kShear || std::abs(dot(c[1], c[2])) > kShear)
    throw InputError("", "", "a moving object's transform has shear, which glTF animations cannot express");
  out.scale = {s[0], s[1], s[2]};
  // Rotation matrix (columns c) to a unit quaternion, from its largest diagonal term for accuracy.
  const double r00 = c[0].x, r11 = c[1].y, r22 = c[2].z, trace = r00 + r11 + r22;
  double q[4];  // x, y, z, w
  if (trace > 0) {
    const double k = 0.5 / std::sqrt(trace + 1.0);
    q[3] = 0.25 / k, q[0] = (c[1].z - c[2].y) * k, q[1] = (c[2].x - c[0].z) * k, q[2] = (c[0].y - c[1].x) * k;
  } else if (r00 > r11 && r00 > r22) {
    const double k = 2.0 * std::sqrt(1.0 + r00 - r11 - r22);
    q[3] = (c[1].z - c[2].y) / k, q[0] = 0.25 * k, q[1] = (c[1].x + c[0].y) / k, q[2] = (c[2].x + c[0].z) / k;
  } else if (r11 > r22) {
    const double k = 2.0 * std::sqrt(1.0 + r11 - r00 - r22);
    q[3] = (c[2].x - c[0].z) / k, q[0] = (c[1].x + c[0].y) / k, q[1] = 0.25 * k, q[2] = (c[2].y + c[1].z) / k;
  } else {
    const double k = 2.0 * std::sqrt(1.0 + r22 - r00 - r11);
    q[3] = (c[0].y - c[1].x) / k, q[0] = (c[2].x + c[0].z) / k, q[1] = (c[2].y + c[1].z) / k, q[2] = 0.25 * k;
  }
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int i = 0; i < 4; ++i) out.rotation[i] = static_cast<float>(q[i] / n);
  return out;
}

bool is_identity(const Transform& m) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j)
      if (m.at(i, j) != (i == j ? 1.0f : 0.0f)) return false;
  return true;
}

}  // namespace

void write_bake_glb(const std::string& path, const Scene& scene, const std::vector<BakedMesh>& meshes,
                    const GlbLightmap* lightmap, const BakeNormalisation& normalisation,
                    const GlbAnimation* animation) {
  GlbBuilder glb;
  nlohmann::json document = {{"asset", {{"version", "2.0"}, {"generator", "obscura bake"}}}, {"scene", 0}};
  nlohmann::json nodes = nlohmann::json::array(), gltf_meshes = nlohmann::json::array();
  nlohmann::json images = nlohmann::json::array(), textures = nlohmann::json::array();
  nlohmann::json samplers = nlohmann::json::array();
  const auto add_image = [&](const std::vector<uint8_t>& png, const std::string& name, int sampler) {
    const int view = glb.add_view(png.data(), png.size(), 0);
    images.push_back({{"bufferView", view}, {"mimeType", "image/png"}, {"name", name}});
    textures.push_back({{"source", images.size() - 1}, {"sampler", sampler}});
    return static_cast<int>(textures.size() - 1);
  };

  // Only the materials the exported meshes use (--objects leaves the others out).
  std::vector<int> material_slot(scene.materials.size(), -1);
  std::vector<uint32_t> used;
  for (const BakedMesh& m : meshes) {
    if (m.indices.empty()) continue;
    const uint32_t i = m.material < scene.materials.size() ? m.material : 0;
    if (!scene.materials.empty() && material_slot[i] < 0) {
      material_slot[i] = static_cast<int>(used.size());
      used.push_back(i);
    }
  }

  // Base colour images, one per distinct (colour, coverage) pair; tiled like the renderer's lookups.
  std::map<std::pair<const Texture*, const Texture*>, int> base_textures;
  std::vector<int> base_texture_of(used.size(), -1);
  for (size_t k = 0; k < used.size(); ++k) {
    const Material& m = scene.materials[used[k]];
    const Texture* coverage = m.is_alpha_cut() ? m.alpha_texture.get() : nullptr;
    if (!m.color_texture && !coverage) continue;
    const auto key = std::make_pair(m.color_texture.get(), coverage);
    if (!base_textures.count(key)) {
      if (samplers.empty())
        samplers.push_back({{"magFilter", kLinear}, {"minFilter", kLinear}, {"wrapS", kRepeat}, {"wrapT", kRepeat}});
      base_textures[key] = add_image(encode_texture_png(base_color_image(m), path), m.name + " base colour", 0);
    }
    base_texture_of[k] = base_textures[key];
  }

  int occlusion_texture = -1, lightmap_texture = -1;
  if (lightmap) {
    // Lightmaps are never tiled: clamp, so bilinear filtering at the border stays inside.
    samplers.push_back(
        {{"magFilter", kLinear}, {"minFilter", kLinear}, {"wrapS", kClampToEdge}, {"wrapT", kClampToEdge}});
    const int clamp = static_cast<int>(samplers.size() - 1);
    occlusion_texture = add_image(lightmap->occlusion_png, "occlusion", clamp);
    lightmap_texture = add_image(lightmap->obscurance_png, "obscurance", clamp);
  }

  nlohmann::json materials = nlohmann::json::array();
  for (size_t k = 0; k < used.size(); ++k) {
    nlohmann::json mat = gltf_material(scene.materials[used[k]], base_texture_of[k]);
    if (lightmap) {
      mat["occlusionTexture"] = {{"index", occlusion_texture}, {"texCoord", 1}};
      // glTF has no lightmap slot: the RGB obscurance map is named here for engines that use it.
      mat["extras"] = {{"obscura_lightmap", {{"index", lightmap_texture}, {"texCoord", 1}}}};
    }
    materials.push_back(mat);
  }
  if (materials.empty()) materials.push_back({{"name", "default"}});

  std::vector<size_t> weight_channels;  // nodes whose mesh has per-frame targets
  if (animation) {
    const size_t exported =
        size_t(std::count_if(meshes.begin(), meshes.end(), [](const BakedMesh& m) { return !m.indices.empty(); }));
    for (const auto& frame : animation->frames)
      if (frame.size() != exported)
        throw InputError(path, "", "an animation frame does not have one entry per exported mesh");
  }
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
      for (Rgb c : m.obscurance) {
        const Rgb v = normalisation.normalised(c);
        buffer.insert(buffer.end(), {v.r, v.g, v.b});
      }
      attributes["COLOR_0"] = glb.add_accessor(buffer, 3, "VEC3", false);
    }
    if (!m.ambient.empty()) {
      // The local IA (--ambient local) per vertex, raw: glTF has no slot for it, so it is an
      // application-specific attribute (an underscore name), for shaders that light with it.
      buffer.clear();
      for (Rgb ia : m.ambient) buffer.insert(buffer.end(), {ia.r, ia.g, ia.b});
      attributes["_IA"] = glb.add_accessor(buffer, 3, "VEC3", false);
    }
    const int material =
        scene.materials.empty() ? 0 : material_slot[m.material < scene.materials.size() ? m.material : 0];
    const bool textured = !scene.materials.empty() && base_texture_of[size_t(material)] >= 0;
    // glTF puts the uv origin at the image's top left: v flips. A textured mesh without texture
    // coordinates is looked up at uv (0, 0), as the renderer does; TEXCOORD_1 needs a TEXCOORD_0
    // before it, which otherwise repeats the lightmap's.
    const std::vector<Vec2> origin(m.uvs.empty() && textured ? m.positions.size() : 0, Vec2{0, 0});
    const std::vector<Vec2>& uv0 = !m.uvs.empty() ? m.uvs : textured ? origin : m.lightmap_uvs;
    if (!uv0.empty()) {
      buffer.clear();
      for (Vec2 uv : uv0) buffer.insert(buffer.end(), {uv.x, 1.0f - uv.y});
      attributes["TEXCOORD_0"] = glb.add_accessor(buffer, 2, "VEC2", false);
    }
    if (!m.lightmap_uvs.empty()) {
      buffer.clear();
      for (Vec2 uv : m.lightmap_uvs) buffer.insert(buffer.end(), {uv.x, 1.0f - uv.y});
      attributes["TEXCOORD_1"] = glb.add_accessor(buffer, 2, "VEC2", false);
    }
    const int indices = glb.add_indices(m.indices);
    nlohmann::json primitive = {{"attributes", attributes}, {"indices", indices}, {"material", material}, {"mode", 4}};
    nlohmann::json mesh = {{"name", m.name}};
    const size_t slot = nodes.size();  // this mesh's index among the non-empty ones
    if (animation && !m.obscurance.empty()) {
      bool changes = false;
      for (const auto& frame : animation->frames) changes = changes || !frame.at(slot).vertices.empty();
      if (changes) {
        // One target per later frame: the change of the normalised W, at the vertices that changed.
        nlohmann::json targets = nlohmann::json::array(), names = nlohmann::json::array();
        for (size_t k = 0; k < animation->frames.size(); ++k) {
          const GlbMeshFrame& f = animation->frames[k].at(slot);
          std::vector<uint32_t> changed;
          std::vector<float> deltas;
          for (size_t i = 0; i < f.vertices.size(); ++i) {
            const uint32_t v = f.vertices[i];
            if (v >= m.obscurance.size()) throw InputError(path, "", "an animation frame names a vertex the mesh lacks");
            const Rgb before = normalisation.normalised(m.obscurance[v]), after = normalisation.normalised(f.obscurance[i]);
            if (before.r == after.r && before.g == after.g && before.b == after.b) continue;
            changed.push_back(v);
            deltas.insert(deltas.end(), {after.r - before.r, after.g - before.g, after.b - before.b});
          }
          targets.push_back({{"COLOR_0", glb.add_sparse_accessor(m.positions.size(), changed, deltas, "VEC3")}});
          names.push_back("frame " + std::to_string(k + 1));
        }
        primitive["targets"] = targets;
        mesh["weights"] = std::vector<float>(animation->frames.size(), 0.0f);
        mesh["extras"] = {{"targetNames", names}};
        weight_channels.push_back(slot);
      }
    }
    mesh["primitives"] = nlohmann::json::array({primitive});
    gltf_meshes.push_back(mesh);
    nodes.push_back({{"name", m.name}, {"mesh", gltf_meshes.size() - 1}});
  }
  if (animation && !animation->frames.empty()) {
    // Key times: the first frame at 0 s, then one per frame.
    const size_t keys = animation->frames.size() + 1;
    std::vector<float> times(keys);
    for (size_t k = 0; k < keys; ++k) times[k] = static_cast<float>(k / animation->fps);
    const int input = glb.add_accessor(times, 1, "SCALAR", true, 0);
    nlohmann::json samplers = nlohmann::json::array(), channels = nlohmann::json::array();
    const auto add_channel = [&](size_t node, const char* target, const std::vector<float>& output, int components,
                                 const char* type, const char* interpolation) {
      samplers.push_back({{"input", input},
                          {"output", glb.add_accessor(output, components, type, false, 0)},
                          {"interpolation", interpolation}});
      channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", node}, {"path", target}}}});
    };
    for (size_t node : weight_channels) {
      // STEP: at frame k (k >= 1) target k - 1 alone has weight 1; at the first frame none.
      const size_t targets = animation->frames.size();
      std::vector<float> weights(keys * targets, 0.0f);
      for (size_t k = 1; k < keys; ++k) weights[k * targets + (k - 1)] = 1.0f;
      add_channel(node, "weights", weights, 1, "SCALAR", "STEP");
    }
    for (size_t node = 0; node < nodes.size(); ++node) {
      bool moves = false;
      for (const auto& frame : animation->frames) moves = moves || !is_identity(frame.at(node).motion);
      if (!moves) continue;
      std::vector<float> translation = {0, 0, 0}, rotation = {0, 0, 0, 1}, scale = {1, 1, 1};
      for (const auto& frame : animation->frames) {
        Trs trs;
        try {
          trs = decompose(frame.at(node).motion);
        } catch (const InputError& e) {
          throw InputError(path, "", std::string(e.what()) + " (object " + nodes[node]["name"].get<std::string>() + ")");
        }
        // Neighbouring keys on the same side of the quaternion sphere, so LINEAR takes the short way.
        const float* last = &rotation[rotation.size() - 4];
        float d = 0;
        for (int i = 0; i < 4; ++i) d += last[i] * trs.rotation[i];
        if (d < 0) for (float& q : trs.rotation) q = -q;
        translation.insert(translation.end(), {trs.translation.x, trs.translation.y, trs.translation.z});
        rotation.insert(rotation.end(), trs.rotation.begin(), trs.rotation.end());
        scale.insert(scale.end(), {trs.scale.x, trs.scale.y, trs.scale.z});
      }
      add_channel(node, "translation", translation, 3, "VEC3", "LINEAR");
      add_channel(node, "rotation", rotation, 4, "VEC4", "LINEAR");
      add_channel(node, "scale", scale, 3, "VEC3", "LINEAR");
    }
    if (!channels.empty())
      document["animations"] = {{{"name", "obscura bake"}, {"samplers", samplers}, {"channels", channels}}};
  }
  nlohmann::json scene_nodes = nlohmann::json::array();
  for (size_t i = 0; i < nodes.size(); ++i) scene_nodes.push_back(i);
  document["nodes"] = nodes;
  document["meshes"] = gltf_meshes;
  document["materials"] = materials;
  document["scenes"] = {{{"nodes", scene_nodes}}};
  if (!images.empty()) {
    document["images"] = images;
    document["textures"] = textures;
    document["samplers"] = samplers;
  }
  bool local_ambient = false;
  for (const BakedMesh& m : meshes) local_ambient = local_ambient || !m.ambient.empty();
  const std::string open = normalisation.color_bleeding ? "Rave " + rgb_text(normalisation.average_reflectivity) : "1";
  document["extras"] = {
      {"obscura",
       {{"W_normalisation",
         "COLOR_0 and extras.obscura_lightmap hold W / W_open per channel, clamped to [0, 1], where W_open = " + open +
             " is the obscurance of an unoccluded point (" +
             (normalisation.color_bleeding ? "colour bleeding" : "no colour bleeding") +
             "); occlusionTexture holds the AO when baked, else luminance(W) / luminance(W_open), clamped. Raw W is in "
             "the bake's EXR and CSV outputs."},
        {"color_bleeding", normalisation.color_bleeding},
        {"W_open", {normalisation.open_value().r, normalisation.open_value().g, normalisation.open_value().b}},
        {"Rave",
         {normalisation.average_reflectivity.r, normalisation.average_reflectivity.g,
          normalisation.average_reflectivity.b}},
        {"IA",
         {normalisation.ambient_intensity.r, normalisation.ambient_intensity.g, normalisation.ambient_intensity.b}},
        {"indirect_light", local_ambient ? "base colour x _IA x W = base colour x _IA x W_open x COLOR_0 (_IA: the "
                                           "local ambient term per vertex; IA above is the scene's)"
                                         : "base colour x IA x W = base colour x IA x W_open x COLOR_0"}}}};
  std::string bytes;
  try {
    bytes = glb.finish(document);
  } catch (const InputError& e) {
    throw InputError(path, "", e.what());
  }
  write_file_atomically(path, bytes);
}

}  // namespace obscura
