// Mesh import through assimp: walks the node graph (instances become copies), converts materials
// and textures, and cleans every mesh before it joins the scene.
#include "scene/mesh_import.h"

#include <assimp/GltfMaterial.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <regex>
#include <utility>

#include "core/error.h"
#include "core/file_extension.h"
#include "image/tone_map.h"
#include "scene/mesh_animation.h"
#include "scene/mesh_file_checks.h"
#include "scene/percent_decoded.h"
#include "scene/ply_reader.h"

namespace obscura {
namespace {

namespace fs = std::filesystem;

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open file");
  std::string bytes(std::istreambuf_iterator<char>(in), {});
  if (in.bad()) throw InputError(path, "", "cannot read file");
  return bytes;
}

Transform to_transform(const aiMatrix4x4& m) {
  return Transform::from_rows({{{m.a1, m.a2, m.a3, m.a4}, {m.b1, m.b2, m.b3, m.b4}, {m.c1, m.c2, m.c3, m.c4}}});
}

float unit(float v) { return std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.0f; }
Rgb unit(const aiColor4D& c) { return {unit(c.r), unit(c.g), unit(c.b)}; }
float non_negative(float v) { return std::isfinite(v) ? std::max(v, 0.0f) : 0.0f; }

float srgb_to_linear(uint8_t v) {
  const float c = v / 255.0f;
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

// "line 12" when assimp's message names a line (its OBJ and PLY parsers do), else empty.
std::string line_in_message(const std::string& message) {
  static const std::regex pattern("\\bline[ :#]*([0-9]+)", std::regex::icase);
  std::smatch match;
  return std::regex_search(message, match, pattern) ? "line " + match[1].str() : "";
}

// True when the file holds nothing but white space (assimp rejects such files as too small).
bool is_blank(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char c;
  while (in.get(c))
    if (!std::isspace(static_cast<unsigned char>(c))) return false;
  return true;
}

// The JSON of a glTF file (.gltf, or a .glb's JSON chunk), for what assimp 5.2 does not read; null
// for other formats or unreadable JSON (assimp reports those problems itself).
nlohmann::json gltf_json(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != ".gltf" && ext != ".glb") return nullptr;
  std::ifstream in(path, std::ios::binary);
  std::string text;
  if (ext == ".glb") {  // 12-byte header, then the JSON chunk: length, type "JSON", data
    uint32_t header[5] = {};
    if (!in.read(reinterpret_cast<char*>(header), sizeof header) || header[0] != 0x46546C67u ||
        header[4] != 0x4E4F534Au || header[3] > header[2])
      return nullptr;
    text.resize(header[3]);
    if (!in.read(text.data(), static_cast<std::streamsize>(text.size()))) return nullptr;
  } else {
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  nlohmann::json doc = nlohmann::json::parse(text, nullptr, false);
  return doc.is_discarded() ? nlohmann::json(nullptr) : doc;
}

// Emission strength per glTF material (KHR_materials_emissive_strength, which assimp 5.2 does not
// read), in the file's material order; 1 where absent. Empty without glTF materials.
std::vector<float> gltf_emissive_strengths(const nlohmann::json& doc) {
  if (!doc.is_object() || !doc.contains("materials") || !doc["materials"].is_array()) return {};
  std::vector<float> strengths;
  for (const auto& m : doc["materials"]) {
    float strength = 1;
    if (m.is_object() && m.contains("extensions") && m["extensions"].is_object()) {
      const auto& ext_obj = m["extensions"];
      const auto it = ext_obj.find("KHR_materials_emissive_strength");
      if (it != ext_obj.end() && it->is_object() && it->contains("emissiveStrength") &&
          (*it)["emissiveStrength"].is_number())
        strength = (*it)["emissiveStrength"].get<float>();
    }
    strengths.push_back(strength);
  }
  return strengths;
}

// Resolves and decodes the textures materials refer to, each file or embedded image once.
class TextureLoader {
 public:
  TextureLoader(const aiScene& scene, const std::string& file, Warnings& warnings)
      : scene_(scene), file_(file), dir_(fs::path(file).parent_path()), warnings_(warnings) {}

  std::shared_ptr<const Texture> get(const std::string& reference) {
    if (reference.empty()) return nullptr;
    if (const auto [embedded, index] = scene_.GetEmbeddedTextureAndIndex(reference.c_str()); embedded) {
      const std::string key = "*" + std::to_string(index);
      if (const auto it = cache_.find(key); it != cache_.end()) return it->second;
      return cache_[key] = decode_embedded(*embedded, file_ + " texture " + key);
    }
    const fs::path path = resolve(reference);
    const std::string key = path.string();
    if (const auto it = cache_.find(key); it != cache_.end()) return it->second;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
      warnings_.add("textures not found (material colour used)", key);
      return cache_[key] = nullptr;
    }
    try {
      return cache_[key] = std::make_shared<const Texture>(load_texture(key));
    } catch (const InputError& e) {
      warnings_.add("textures that could not be decoded (material colour used)", e.what());
      return cache_[key] = nullptr;
    }
  }

 private:
  // Relative to the model's folder. Also tried: forward slashes for the backslashes that Windows
  // exporters write, percent-decoding (glTF URIs), and the bare file name next to the model (for
  // absolute paths from the author's machine). Falls back to the plain reading when none exists.
  fs::path resolve(const std::string& reference) const {
    std::string slashes = reference;
    std::replace(slashes.begin(), slashes.end(), '\\', '/');
    const fs::path candidates[] = {dir_ / reference, dir_ / slashes, dir_ / percent_decoded(slashes),
                                   dir_ / fs::path(slashes).filename()};
    for (const fs::path& p : candidates) {
      std::error_code ec;
      if (fs::is_regular_file(p, ec)) return p.lexically_normal();
    }
    return candidates[0].lexically_normal();
  }

  std::shared_ptr<const Texture> decode_embedded(const aiTexture& t, const std::string& name) {
    try {
      if (t.mHeight == 0) {  // compressed image file (PNG, JPEG, ...) of mWidth bytes
        const auto* bytes = reinterpret_cast<const uint8_t*>(t.pcData);
        return std::make_shared<const Texture>(decode_texture(std::vector<uint8_t>(bytes, bytes + t.mWidth), name));
      }
      const size_t n = size_t(t.mWidth) * t.mHeight;  // raw 8-bit BGRA texels, sRGB-encoded
      std::vector<Rgb> texels(n);
      std::vector<float> alpha(n);
      bool opaque = true;
      for (size_t i = 0; i < n; ++i) {
        const aiTexel& p = t.pcData[i];
        texels[i] = {srgb_to_linear(p.r), srgb_to_linear(p.g), srgb_to_linear(p.b)};
        alpha[i] = p.a / 255.0f;
        opaque = opaque && p.a == 255;
      }
      if (opaque) alpha.clear();
      return std::make_shared<const Texture>(int(t.mWidth), int(t.mHeight), std::move(texels), std::move(alpha));
    } catch (const InputError& e) {
      warnings_.add("textures that could not be decoded (material colour used)", e.what());
      return nullptr;
    }
  }

  const aiScene& scene_;
  std::string file_;
  fs::path dir_;
  Warnings& warnings_;
  std::map<std::string, std::shared_ptr<const Texture>> cache_;  // by resolved path or "*index"
};

// A coverage texture from a grey opacity map (OBJ `map_d` without an alpha channel): coverage is the
// encoded grey level, read back at the texel centres.
std::shared_ptr<const Texture> coverage_from_grey(const Texture& t) {
  const int w = t.width(), h = t.height();
  std::vector<Rgb> texels(size_t(w) * h, Rgb(1.0f));
  std::vector<float> alpha(size_t(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Rgb c = t.lookup({(x + 0.5f) / w, 1.0f - (y + 0.5f) / h});  // row 0 is the top: v = 1
      const float grey = (linear_to_srgb(c.r) + linear_to_srgb(c.g) + linear_to_srgb(c.b)) / 3.0f;
      alpha[size_t(y) * w + x] = std::clamp(grey, 0.0f, 1.0f);
    }
  return std::make_shared<const Texture>(w, h, std::move(texels), std::move(alpha));
}

// Alpha: OBJ `map_d` (an opacity texture, its alpha channel or else its grey level) is a cut-out.
// glTF's coverage is the base colour factor's alpha times the base colour texture's:
// `alphaMode: MASK` cuts where it is below `alphaCutoff` (default 0.5), `BLEND` lets rays through
// with probability 1 - coverage; OPAQUE (the default) ignores alpha, as the glTF spec says.
void convert_alpha(const aiMaterial& m, float base_alpha, TextureLoader& textures, Material& out) {
  aiString path;
  if (m.GetTextureCount(aiTextureType_OPACITY) > 0 && m.GetTexture(aiTextureType_OPACITY, 0, &path) == AI_SUCCESS)
    if (const auto t = textures.get(path.C_Str())) out.alpha_texture = t->has_alpha() ? t : coverage_from_grey(*t);
  aiString mode;
  if (m.Get(AI_MATKEY_GLTF_ALPHAMODE, mode) != AI_SUCCESS) return;
  const std::string name = mode.C_Str();
  if (name != "MASK" && name != "BLEND") return;
  if (out.color_texture && out.color_texture->has_alpha()) out.alpha_texture = out.color_texture;
  out.alpha_factor = std::isfinite(base_alpha) ? std::clamp(base_alpha, 0.0f, 1.0f) : 1.0f;
  if (name == "BLEND") {
    out.alpha_mode = Material::AlphaMode::kBlend;
    return;
  }
  float cutoff = 0.5f;
  if (m.Get(AI_MATKEY_GLTF_ALPHACUTOFF, cutoff) == AI_SUCCESS && std::isfinite(cutoff))
    out.alpha_cutoff = std::clamp(cutoff, 0.0f, 1.0f);
}

Material convert_material(const aiMaterial& m, unsigned index, float emissive_strength, TextureLoader& textures) {
  Material out;
  aiString name;
  out.name =
      m.Get(AI_MATKEY_NAME, name) == AI_SUCCESS && name.length > 0 ? name.C_Str() : "material " + std::to_string(index);
  aiColor4D color(0.8f, 0.8f, 0.8f, 1.0f);
  if (m.Get(AI_MATKEY_BASE_COLOR, color) == AI_SUCCESS || m.Get(AI_MATKEY_COLOR_DIFFUSE, color) == AI_SUCCESS)
    out.color = unit(color);
  for (aiTextureType type : {aiTextureType_BASE_COLOR, aiTextureType_DIFFUSE}) {
    aiString path;
    if (m.GetTextureCount(type) > 0 && m.GetTexture(type, 0, &path) == AI_SUCCESS) {
      out.color_texture = textures.get(path.C_Str());
      break;
    }
  }
  convert_alpha(m, color.a, textures, out);

  aiColor4D emissive(0, 0, 0, 1);
  float strength = emissive_strength;
  m.Get(AI_MATKEY_COLOR_EMISSIVE, emissive);
  m.Get(AI_MATKEY_EMISSIVE_INTENSITY, strength);  // newer assimp versions read the glTF extension
  out.emission = Rgb(non_negative(emissive.r * strength), non_negative(emissive.g * strength),
                     non_negative(emissive.b * strength));

  float opacity = 1, transmission = 0, ior = 0;
  m.Get(AI_MATKEY_OPACITY, opacity);  // OBJ `d`, or 1 - `Tr`
  m.Get(AI_MATKEY_TRANSMISSION_FACTOR, transmission);
  if (opacity < 0.5f || transmission >= 0.5f) {
    out.transparent = 1;
    out.diffuse = 0;
    // OBJ files without `Ni` report 1 (no refraction), which is not what glass means.
    out.ior = m.Get(AI_MATKEY_REFRACTI, ior) == AI_SUCCESS && std::isfinite(ior) && ior > 1.0f ? ior : 1.5f;
    return out;
  }

  float metallic = 0, roughness = 1;
  if (m.Get(AI_MATKEY_METALLIC_FACTOR, metallic) == AI_SUCCESS) {
    m.Get(AI_MATKEY_ROUGHNESS_FACTOR, roughness);
    if (metallic > 0.5f && roughness < 0.2f) {
      out.specular = unit(metallic);
      out.diffuse = 1 - out.specular;
      out.specular_color = out.color;
    }
  }
  return out;
}

// The triangles of `m` in its own coordinates; other faces are counted into `skipped`.
TriangleMesh convert_mesh(const aiMesh& m, size_t& skipped) {
  TriangleMesh out;
  out.positions.resize(m.mNumVertices);
  for (unsigned i = 0; i < m.mNumVertices; ++i)
    out.positions[i] = {m.mVertices[i].x, m.mVertices[i].y, m.mVertices[i].z};
  if (m.HasNormals()) {
    out.normals.resize(m.mNumVertices);
    for (unsigned i = 0; i < m.mNumVertices; ++i) out.normals[i] = {m.mNormals[i].x, m.mNormals[i].y, m.mNormals[i].z};
  }
  if (m.HasTextureCoords(0)) {
    out.uvs.resize(m.mNumVertices);
    for (unsigned i = 0; i < m.mNumVertices; ++i) out.uvs[i] = {m.mTextureCoords[0][i].x, m.mTextureCoords[0][i].y};
  }
  if (m.HasTextureCoords(1)) {  // a second set is a lightmap layout by convention (glTF TEXCOORD_1)
    out.lightmap_uvs.resize(m.mNumVertices);
    for (unsigned i = 0; i < m.mNumVertices; ++i)
      out.lightmap_uvs[i] = {m.mTextureCoords[1][i].x, m.mTextureCoords[1][i].y};
  }
  out.indices.reserve(size_t(m.mNumFaces) * 3);
  for (unsigned f = 0; f < m.mNumFaces; ++f) {
    const aiFace& face = m.mFaces[f];
    if (face.mNumIndices != 3) {
      ++skipped;
      continue;
    }
    out.indices.insert(out.indices.end(), face.mIndices, face.mIndices + 3);
  }
  return out;
}

// PLY goes through our own reader (scene/ply_reader.h), never assimp: one object named after the
// file, one material (PLY has none; `comment TextureFile` names a colour texture).
size_t import_ply_file(const std::string& path, const MeshImportOptions& options, Scene& scene) {
  PlyMesh ply = parse_ply(read_bytes(path), path, scene.warnings);
  std::string name = fs::path(path).stem().string();
  if (name.empty()) name = "mesh";
  SceneObject object{name, std::move(ply.mesh), 0};
  clean_mesh(object.mesh, path + " mesh '" + name + "'", scene.warnings);
  if (object.mesh.indices.empty()) throw InputError(path, "", "no triangles in file");
  object.mesh.apply(options.transform);
  if (options.material_override) {
    object.material = *options.material_override;
  } else {
    Material m;
    m.name = "default";
    if (!ply.texture_file.empty() && !object.mesh.uvs.empty()) {
      const fs::path texture = fs::path(path).parent_path() / ply.texture_file;
      std::error_code ec;
      if (!fs::is_regular_file(texture, ec)) {
        scene.warnings.add("textures not found (material colour used)", texture.string());
      } else {
        try {
          m.color_texture = std::make_shared<const Texture>(load_texture(texture.string()));
          m.color = Rgb(1.0f);
        } catch (const InputError& e) {
          scene.warnings.add("textures that could not be decoded (material colour used)", e.what());
        }
      }
    }
    object.material = scene.add_material(std::move(m));
  }
  scene.objects.push_back(std::move(object));
  return 1;
}

}  // namespace

size_t import_mesh_file(const std::string& path, const MeshImportOptions& options, Scene& scene) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec) || !std::ifstream(path, std::ios::binary))
    throw InputError(path, "", "cannot open file");
  const std::string ext = lower_extension(path);
  if (ext == ".ply") return import_ply_file(path, options, scene);
  // Only the formats checked there reach assimp, and assimp picks its reader by their extension
  // (it tries signatures only for extensions it does not know).
  check_mesh_file(path, ext);

  Assimp::Importer importer;  // no DefaultLogger is created, so assimp stays silent
  importer.SetPropertyBool(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, true);
  const aiScene* ai =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (!ai) {
    if (is_blank(path)) throw InputError(path, "", "no triangles in file");
    const std::string message = importer.GetErrorString();
    throw InputError(path, line_in_message(message), message.empty() ? "cannot read file" : message);
  }

  // Objects and materials are built aside and appended at the end, so a throw leaves them unchanged
  // in `scene` (only warnings found on the way are kept).
  TextureLoader textures(*ai, path, scene.warnings);
  const nlohmann::json gltf = gltf_json(path);
  const std::vector<float> emissive_strengths = gltf_emissive_strengths(gltf);
  // Node animations: the file's hierarchy as animation nodes, at the scene's frame rate.
  const double fps = scene.animation ? scene.animation->fps : kDefaultFramesPerSecond;
  const std::optional<ImportedAnimation> motion = import_node_animation(
      *ai, gltf, path, options.transform, scene.animation ? scene.animation->nodes.size() : 0, fps, scene.warnings);
  std::vector<std::optional<size_t>> object_nodes;
  std::vector<Material> materials;
  std::vector<std::optional<uint32_t>> material_of(ai->mNumMaterials);
  std::optional<uint32_t> fallback_material;
  const auto material_index = [&](unsigned ai_index) -> uint32_t {
    if (options.material_override) return *options.material_override;
    std::optional<uint32_t>& slot = ai_index < material_of.size() ? material_of[ai_index] : fallback_material;
    if (!slot) {
      slot = static_cast<uint32_t>(scene.materials.size() + materials.size());
      if (ai_index < material_of.size()) {
        materials.push_back(convert_material(*ai->mMaterials[ai_index], ai_index,
                                             ai_index < emissive_strengths.size() ? emissive_strengths[ai_index] : 1.0f,
                                             textures));
      } else {
        Material m;
        m.name = "default";
        materials.push_back(std::move(m));
      }
    }
    return *slot;
  };

  std::vector<SceneObject> objects;
  size_t non_triangles = 0;
  std::string first_non_triangle;
  std::vector<std::pair<const aiNode*, Transform>> stack;
  if (ai->mRootNode)
    stack.emplace_back(ai->mRootNode, options.transform * to_transform(ai->mRootNode->mTransformation));
  while (!stack.empty()) {
    const auto [node, world] = stack.back();
    stack.pop_back();
    for (unsigned c = node->mNumChildren; c-- > 0;)
      stack.emplace_back(node->mChildren[c], world * to_transform(node->mChildren[c]->mTransformation));
    for (unsigned k = 0; k < node->mNumMeshes; ++k) {
      if (node->mMeshes[k] >= ai->mNumMeshes) continue;
      const aiMesh& m = *ai->mMeshes[node->mMeshes[k]];
      std::string name = m.mName.length > 0 ? m.mName.C_Str() : node->mName.C_Str();
      if (name.empty()) name = "mesh " + std::to_string(node->mMeshes[k]);
      const size_t skipped_before = non_triangles;
      SceneObject object{name, convert_mesh(m, non_triangles), 0};
      const std::string source = path + " mesh '" + name + "'";
      if (non_triangles > skipped_before && first_non_triangle.empty()) first_non_triangle = source;
      clean_mesh(object.mesh, source, scene.warnings);
      if (object.mesh.indices.empty()) continue;
      object.mesh.apply(world);
      object.material = material_index(m.mMaterialIndex);
      objects.push_back(std::move(object));
      object_nodes.push_back(motion ? std::optional<size_t>(motion->node_index.at(node)) : std::nullopt);
    }
  }
  if (non_triangles > 0) scene.warnings.add("point and line primitives skipped", first_non_triangle, non_triangles);
  if (objects.empty()) throw InputError(path, "", "no triangles in file");

  for (Material& m : materials) scene.materials.push_back(std::move(m));
  const size_t first_object = scene.objects.size();
  for (SceneObject& o : objects) scene.objects.push_back(std::move(o));
  if (motion) {
    if (!scene.animation) {  // a bare mesh file: its clip's length at the default rate
      Animation a;
      a.fps = fps;
      a.last_frame = std::max(1, static_cast<int>(std::ceil(motion->seconds * fps - 1e-9)));
      scene.animation = std::move(a);
    }
    Animation& a = *scene.animation;
    for (const AnimationNode& n : motion->nodes) a.nodes.push_back(n);
    a.object_node.resize(scene.objects.size());
    for (size_t i = 0; i < object_nodes.size(); ++i) a.object_node[first_object + i] = object_nodes[i];
  }
  return objects.size();
}

}  // namespace obscura
