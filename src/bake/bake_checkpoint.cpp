#include "bake/bake_checkpoint.h"

#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <set>

#include "core/atomic_file.h"
#include "core/error.h"
#include "sampling/hash.h"
#include "scene/scene_json.h"

namespace obscura {

namespace {

// Version 2 stores the fingerprint's parts. Files of another version are refused by name.
constexpr char kMagicPrefix[] = "obscura-bake-";
constexpr char kMagic[16] = "obscura-bake-2\n";
constexpr uint32_t kMaxParts = 1u << 20, kMaxPartName = 4096;

uint64_t hash_bytes(uint64_t h, const void* data, size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  size_t i = 0;
  for (; i + 8 <= size; i += 8) {
    uint64_t word;
    std::memcpy(&word, p + i, 8);
    h = hash_combine(h, word);
  }
  uint64_t tail = 0;
  if (size > i) std::memcpy(&tail, p + i, size - i);  // never with a null `data` (empty vectors)
  return hash_combine(h, tail ^ (uint64_t(size - i) << 56));
}

template <typename T>
uint64_t hash_vector(uint64_t h, const std::vector<T>& v) {
  return hash_bytes(hash_combine(h, v.size()), v.data(), v.size() * sizeof(T));
}

uint64_t hash_text(uint64_t h, const std::string& s) {
  return hash_bytes(hash_combine(h, s.size()), s.data(), s.size());
}

uint64_t hash_json(uint64_t h, const nlohmann::json& j) { return hash_text(h, j.dump()); }

// Builds the part list; every part's digest starts from its name, so equal contents under two
// names never look alike.
struct PartList {
  std::vector<FingerprintPart> parts;
  uint64_t& add(const std::string& name) {
    parts.push_back({name, hash_text(0x6f6273637572610aull, name)});
    return parts.back().digest;
  }
};

// "'glass'", or "3 'glass'" where the name is not unique (imported files repeat names).
template <typename T>
std::vector<std::string> display_names(const std::vector<T>& items) {
  std::map<std::string, size_t> count;
  for (const T& item : items) ++count[item.name];
  std::vector<std::string> out;
  for (size_t i = 0; i < items.size(); ++i)
    out.push_back((count[items[i].name] > 1 ? std::to_string(i) + " " : "") + "'" + items[i].name + "'");
  return out;
}

void add_settings(PartList& list, const nlohmann::json& j, const std::string& path) {
  if (j.is_object() && !j.empty()) {
    for (const auto& item : j.items())
      add_settings(list, item.value(), path.empty() ? item.key() : path + "." + item.key());
    return;
  }
  uint64_t& h = list.add("setting '" + path + "'");
  h = hash_json(h, j);
}

void add_elements(PartList& list, const BakeElements& e) {
  uint64_t& h = list.add("bake elements (points, normals, texels)");
  h = hash_combine(h, uint64_t(e.target));
  h = hash_combine(h, e.elements.size());
  // Field by field: the structs have padding, whose bytes are not defined.
  for (const BakeElement& x : e.elements) {
    const float f[] = {x.position.x,         x.position.y,         x.position.z,  x.origin.x,    x.origin.y,
                       x.origin.z,           x.normal.x,           x.normal.y,    x.normal.z,    x.geometric_normal.x,
                       x.geometric_normal.y, x.geometric_normal.z, x.area,        x.corner[0].x, x.corner[0].y,
                       x.corner[1].x,        x.corner[1].y,        x.corner[2].x, x.corner[2].y};
    h = hash_combine(h, uint64_t(x.object) << 32 | x.triangle);
    h = hash_combine(h, x.usable);
    h = hash_bytes(h, f, sizeof f);
  }
  h = hash_combine(h, uint64_t(uint32_t(e.atlas.width)) << 32 | uint32_t(e.atlas.height));
  h = hash_combine(h, e.texels.size());
  for (const LightmapTexel& t : e.texels) {
    h = hash_combine(h, uint64_t(t.x) << 32 | t.y);
    h = hash_combine(h, uint64_t(t.object) << 32 | t.triangle);
    const float b[] = {t.b1, t.b2};
    h = hash_bytes(h, b, sizeof b);
    h = hash_combine(h, t.centre_covered);
  }
}

template <typename T>
void put(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}
template <typename T>
void put_array(std::string& out, const std::vector<T>& v, size_t first, size_t last) {
  out.append(reinterpret_cast<const char*>(v.data() + first), (last - first) * sizeof(T));
}

struct Reader {
  const std::string& path;
  const std::string& bytes;
  size_t offset = 0;
  void read(void* out, size_t size) {
    if (size > bytes.size() - offset) throw InputError(path, "", "checkpoint is truncated");
    if (size == 0) return;  // `out` may be an empty vector's null data(): memcpy(nullptr, p, 0) is undefined
    std::memcpy(out, bytes.data() + offset, size);
    offset += size;
  }
  template <typename T>
  T get() {
    T v;
    read(&v, sizeof(T));
    return v;
  }
};

}  // namespace

uint64_t BakeFingerprint::digest() const {
  uint64_t h = hash_combine(0x62616b652d667072ull, parts.size());
  for (const FingerprintPart& p : parts) h = hash_combine(hash_text(h, p.name), p.digest);
  return h;
}

BakeFingerprint bake_fingerprint(const Scene& scene, const nlohmann::json& settings, const BakeElements& elements) {
  PartList list;
  add_settings(list, settings, "");

  const std::vector<std::string> materials = display_names(scene.materials);
  uint64_t& material_list = list.add("the materials (their number, names or order)");
  for (const Material& m : scene.materials) material_list = hash_text(material_list, m.name);
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    for (const MaterialFieldValue& f : material_field_values(scene.materials[i])) {
      uint64_t& h = list.add("material " + materials[i] + " field '" + f.key + "'");
      h = hash_json(h, f.value);
      if (f.texture) {
        h = hash_vector(h, f.texture->texels());
        h = hash_vector(h, f.texture->alpha_values());
      }
    }
  }

  const std::vector<std::string> objects = display_names(scene.objects);
  uint64_t& object_list = list.add("the objects (their number, names or order)");
  for (const SceneObject& o : scene.objects) object_list = hash_text(object_list, o.name);
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    const std::string name = "object " + objects[i];
    uint64_t& material = list.add(name + " material");
    material = hash_combine(material, o.material);
    uint64_t& geometry = list.add(name + " geometry");
    geometry = hash_vector(hash_vector(geometry, o.mesh.positions), o.mesh.indices);
    uint64_t& normals = list.add(name + " normals");
    normals = hash_vector(normals, o.mesh.normals);
    uint64_t& uvs = list.add(name + " uvs");
    uvs = hash_vector(uvs, o.mesh.uvs);
    uint64_t& lightmap_uvs = list.add(name + " lightmap uvs");
    lightmap_uvs = hash_vector(lightmap_uvs, o.mesh.lightmap_uvs);
  }

  const nlohmann::json* obscurance =
      settings.is_object() && settings.contains("obscurance") ? &settings["obscurance"] : nullptr;
  if (obscurance && obscurance->is_object() && (obscurance->value("ambient", "") == "lightshot" ||
                                                  obscurance->value("ambient", "") == "local")) {
    uint64_t& h = list.add("lights");
    for (const PointLight& l : scene.point_lights) {
      const float f[] = {l.position.x, l.position.y, l.position.z, l.intensity.r, l.intensity.g, l.intensity.b};
      h = hash_bytes(h, f, sizeof f);
    }
    h = hash_combine(h, scene.point_lights.size());
    for (const DirectionalLight& l : scene.directional_lights) {
      const float f[] = {l.direction.x, l.direction.y, l.direction.z, l.irradiance.r, l.irradiance.g, l.irradiance.b};
      h = hash_bytes(h, f, sizeof f);
    }
    h = hash_combine(h, scene.directional_lights.size());
  }

  add_elements(list, elements);
  return {std::move(list.parts)};
}

std::string fingerprint_differences(const std::vector<FingerprintPart>& saved,
                                    const std::vector<FingerprintPart>& current) {
  std::map<std::string, uint64_t> before;
  for (const FingerprintPart& p : saved) before[p.name] = p.digest;
  std::vector<std::string> found;
  std::set<std::string> now;
  for (const FingerprintPart& p : current) {
    now.insert(p.name);
    const auto it = before.find(p.name);
    if (it == before.end()) found.push_back(p.name + " is new");
    else if (it->second != p.digest) found.push_back(p.name + " differs");
  }
  for (const FingerprintPart& p : saved)
    if (!now.count(p.name)) found.push_back(p.name + " is gone");
  std::string out;
  const size_t shown = std::min<size_t>(found.size(), 4);
  for (size_t i = 0; i < shown; ++i) out += (i ? "; " : "") + found[i];
  if (found.size() > shown) out += "; and " + std::to_string(found.size() - shown) + " more";
  return out;
}

void save_checkpoint(const std::string& path, const BakeCheckpoint& checkpoint, const BakeValues& values) {
  std::string out(kMagic, sizeof kMagic);
  put(out, checkpoint.fingerprint);
  put(out, uint32_t(checkpoint.parts.size()));
  for (const FingerprintPart& p : checkpoint.parts) {
    put(out, uint32_t(p.name.size()));
    out += p.name;
    put(out, p.digest);
  }
  put(out, uint64_t(values.size()));
  put(out, checkpoint.chunk_size);
  put(out, uint8_t(values.ao.empty() ? 0 : 1));
  put(out, uint64_t(checkpoint.done.size()));
  out.append(reinterpret_cast<const char*>(checkpoint.done.data()), checkpoint.done.size());
  for (size_t c = 0; c < checkpoint.done.size(); ++c) {
    if (!checkpoint.done[c]) continue;
    const size_t first = c * checkpoint.chunk_size, last = std::min(values.size(), first + checkpoint.chunk_size);
    put_array(out, values.obscurance, first, last);
    put_array(out, values.std_error, first, last);
    if (!values.ao.empty()) put_array(out, values.ao, first, last);
    put_array(out, values.rays, first, last);
    put_array(out, values.valid, first, last);
  }
  put(out, hash_bytes(0, out.data(), out.size()));  // detects a damaged file
  write_file_atomically(path, out);
}

void load_checkpoint(const std::string& path, BakeCheckpoint& checkpoint, BakeValues& values) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open checkpoint (nothing to resume)");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t prefix = sizeof kMagicPrefix - 1;
  if (bytes.size() < sizeof kMagic + 8 || std::memcmp(bytes.data(), kMagicPrefix, prefix) != 0)
    throw InputError(path, "", "not an obscura bake checkpoint");
  if (std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    const std::string version = bytes.substr(prefix, bytes.find('\n', prefix) - prefix).substr(0, 16);
    throw InputError(path, "",
                     "checkpoint format version '" + version +
                         "' (this build writes version 2); delete it or bake without --resume");
  }
  uint64_t stored_sum;
  std::memcpy(&stored_sum, bytes.data() + bytes.size() - 8, 8);
  if (hash_bytes(0, bytes.data(), bytes.size() - 8) != stored_sum) throw InputError(path, "", "checkpoint is damaged");
  const std::string body = bytes.substr(0, bytes.size() - 8);
  Reader r{path, body, sizeof kMagic};
  const uint64_t fingerprint = r.get<uint64_t>();
  const uint32_t part_count = r.get<uint32_t>();
  if (part_count > kMaxParts || part_count * 12ull > body.size())  // each part takes at least 12 bytes
    throw InputError(path, "", "checkpoint is damaged (part count)");
  std::vector<FingerprintPart> parts(part_count);
  for (FingerprintPart& p : parts) {
    const uint32_t length = r.get<uint32_t>();
    if (length > kMaxPartName) throw InputError(path, "", "checkpoint is damaged (part name)");
    p.name.resize(length);
    r.read(p.name.data(), length);
    p.digest = r.get<uint64_t>();
  }
  const uint64_t elements = r.get<uint64_t>();
  const uint32_t chunk_size = r.get<uint32_t>();
  const bool has_ao = r.get<uint8_t>() != 0;
  const uint64_t chunks = r.get<uint64_t>();
  const std::string refused = "checkpoint was made for another scene or other settings";
  const std::string advice = "; delete it or bake without --resume";
  if (fingerprint != checkpoint.fingerprint) {
    const std::string what = fingerprint_differences(parts, checkpoint.parts);
    throw InputError(path, "", refused + (what.empty() ? "" : ": " + what) + advice);
  }
  if (elements != values.size())
    throw InputError(path, "",
                     refused + ": it holds " + std::to_string(elements) + " elements, this bake has " +
                         std::to_string(values.size()) + advice);
  if (has_ao != !values.ao.empty())
    throw InputError(path, "",
                     refused + (has_ao ? ": it has AO, this bake has none" : ": this bake has AO, it has none") +
                         advice);
  if (chunk_size != checkpoint.chunk_size || chunks != checkpoint.done.size())
    throw InputError(path, "",
                     refused + ": it is in chunks of " + std::to_string(chunk_size) +
                         " elements, this bake in chunks of " + std::to_string(checkpoint.chunk_size) + advice);
  std::vector<uint8_t> done(chunks);
  r.read(done.data(), done.size());
  for (size_t c = 0; c < chunks; ++c) {
    if (!done[c]) continue;
    const size_t first = c * chunk_size, last = std::min<size_t>(elements, first + chunk_size);
    if (first >= last) throw InputError(path, "", "checkpoint is damaged (chunk beyond the last element)");
    const size_t n = last - first;
    r.read(values.obscurance.data() + first, n * sizeof(Rgb));
    r.read(values.std_error.data() + first, n * sizeof(Rgb));
    if (has_ao) r.read(values.ao.data() + first, n * sizeof(float));
    r.read(values.rays.data() + first, n * sizeof(uint32_t));
    r.read(values.valid.data() + first, n * sizeof(uint8_t));
  }
  if (r.offset != body.size()) throw InputError(path, "", "checkpoint has trailing data");
  checkpoint.done = std::move(done);
}

}  // namespace obscura
