#include "scene/scene_json.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <span>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "core/json_keys.h"
#include "core/json_values.h"
#include "geometry/primitives.h"
#include "image/texture.h"
#include "scene/animation_json.h"
#include "scene/json_reader.h"
#include "scene/mesh_import.h"

namespace obscura {
namespace {

using nlohmann::json;
using namespace json_reading;

// ---------------------------------------------------------------------------------------------
// Syntax: a SAX handler that builds the document, rejects duplicate keys and turns the parser's
// byte offset into a line and column.

std::string line_and_column(const std::string& text, size_t byte_position) {
  // nlohmann reports the 1-based count of bytes read, the last of which is the offending one.
  const size_t offset = std::min(byte_position == 0 ? 0 : byte_position - 1, text.size());
  size_t line = 1, line_start = 0;
  for (size_t i = 0; i < offset; ++i)
    if (text[i] == '\n') ++line, line_start = i + 1;
  return "line " + std::to_string(line) + ", column " + std::to_string(offset - line_start + 1);
}

class DocumentBuilder {
 public:
  DocumentBuilder(const std::string& text, const std::string& file) : text_(text), file_(file) {}
  json take() { return std::move(root_); }

  bool null() { return put(nullptr); }
  bool boolean(bool v) { return put(v); }
  bool number_integer(json::number_integer_t v) { return put(v); }
  bool number_unsigned(json::number_unsigned_t v) { return put(v); }
  bool number_float(json::number_float_t v, const json::string_t&) { return put(v); }
  bool string(json::string_t& v) { return put(std::move(v)); }
  bool binary(json::binary_t&) { return false; }  // only binary formats (CBOR, ...) produce these
  bool start_object(std::size_t) {
    stack_.push_back({insert(json::object()), {}});
    return true;
  }
  bool key(json::string_t& k) {
    Frame& top = stack_.back();
    top.key = k;
    if (top.value->contains(k)) throw InputError(file_, "key " + path(), "duplicate key '" + k + "'");
    return true;
  }
  bool end_object() { return pop(); }
  bool start_array(std::size_t) {
    stack_.push_back({insert(json::array()), {}});
    return true;
  }
  bool end_array() { return pop(); }
  bool parse_error(std::size_t position, const std::string&, const json::exception& ex) {
    // "[json.exception.parse_error.101] parse error at line 1, column 2: syntax error ..." -> the
    // part after the location, which we compute ourselves from the byte offset.
    std::string message = ex.what();
    if (const size_t bracket = message.find("] "); bracket != std::string::npos) message = message.substr(bracket + 2);
    if (message.rfind("parse error", 0) == 0)
      if (const size_t colon = message.find(": "); colon != std::string::npos) message = message.substr(colon + 2);
    if (ex.id == 406) message += " (numbers must be finite)";
    throw InputError(file_, line_and_column(text_, position), "JSON " + message);
  }

 private:
  struct Frame {
    json* value;
    std::string key;  // the key being read, in an object
  };
  std::string path() const {
    std::string p;
    for (const Frame& f : stack_)
      p = f.value->is_object() ? child(p, f.key) : child(p, f.value->empty() ? 0 : f.value->size() - 1);
    return p;
  }
  json* insert(json v) {
    if (stack_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    json& parent = *stack_.back().value;
    if (parent.is_object()) {
      json& slot = parent[stack_.back().key];
      slot = std::move(v);
      return &slot;
    }
    parent.push_back(std::move(v));
    return &parent.back();
  }
  bool put(json v) {
    insert(std::move(v));
    return true;
  }
  bool pop() {
    stack_.pop_back();
    return true;
  }
  const std::string& text_;
  const std::string& file_;
  json root_;
  std::vector<Frame> stack_;
};

json parse_document(const std::string& text, const std::string& file) {
  DocumentBuilder builder(text, file);
  json::sax_parse(text, &builder);
  return builder.take();
}

// ---------------------------------------------------------------------------------------------
// Schema.

class SceneReader : private JsonReader {
 public:
  SceneReader(const std::string& file, std::filesystem::path base_dir, Scene& scene)
      : JsonReader(file), base_dir_(std::move(base_dir)), scene_(scene) {}

  void read(const json& root) {
    if (!root.is_object()) fail("", "expected a JSON object at the top level, got " + std::string(root.type_name()));
    read_version(root);
    check_known_keys(root, "",
                     {"version", "camera", "materials", "objects", "lights", "animation", "render", "obscurance"}, file_);
    // The frame rate and range first: mesh files with their own animations convert their times
    // to frames with it.
    const json* animation = find(root, "animation");
    if (animation) read_animation_frames(*animation, "/animation", file_, scene_);
    if (const json* j = find(root, "materials")) read_materials(*j, "/materials");
    if (const json* j = find(root, "camera")) read_camera(*j, "/camera");
    if (const json* j = find(root, "objects")) {
      expect_array(*j, "/objects");
      for (size_t i = 0; i < j->size(); ++i) read_object((*j)[i], child("/objects", i));
    }
    if (const json* j = find(root, "lights")) {
      expect_array(*j, "/lights");
      for (size_t i = 0; i < j->size(); ++i) read_light((*j)[i], child("/lights", i));
    }
    if (animation) read_animation_tracks(*animation, "/animation", file_, targets_, scene_);
    for (const char* block : {"render", "obscurance"}) {
      if (const json* j = find(root, block)) {
        expect_object(*j, std::string("/") + block);
        scene_.settings[block] = *j;
      }
    }
    for (const auto& [name, def] : material_defs_)
      if (!material_index_.count(name)) scene_.warnings.add("materials defined but not used", file_ + " " + name);
    if (scene_.triangle_count() == 0) throw InputError(file_, "", "scene has no geometry");
    if (scene_.materials.empty()) default_material();
  }

 private:
  Rgb reflectance(const json& j, const std::string& path) {
    const Rgb c = color(j, path);
    if (c.max_component() > 1) scene_.warnings.add("reflectances above 1 (not energy conserving)", file_ + " " + path);
    return c;
  }
  std::filesystem::path existing_file(const json& j, const std::string& path, const char* what) const {
    const std::string& name = string(j, path);
    if (name.empty()) fail(path, std::string(what) + " file name is empty");
    std::filesystem::path p(name);
    if (p.is_relative()) p = base_dir_ / p;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(p, ec))
      fail(path, std::string(what) + " file not found: " + p.string());
    return p;
  }

  void read_version(const json& root) const {
    const int64_t version = integer(require(root, "", "version"), "/version");
    if (version != kSceneFormatVersion)
      fail("/version", "unsupported version " + std::to_string(version) + " (this build reads " +
                           std::to_string(kSceneFormatVersion) + ")");
  }

  void read_camera(const json& j, const std::string& path) {
    check_known_keys(j, path, {"position", "look_at", "up", "fov"}, file_);
    Camera c;
    c.position = vec3(require(j, path, "position"), child(path, "position"));
    c.look_at = vec3(require(j, path, "look_at"), child(path, "look_at"));
    if (const json* up = find(j, "up")) c.up = direction(*up, child(path, "up"));
    if (const json* fov = find(j, "fov")) c.fov_degrees = number_in(*fov, child(path, "fov"), 0, 180, true, true);
    const Vec3 view = c.look_at - c.position;
    if (!(length(view) > 0)) fail(child(path, "look_at"), "look_at must differ from position");
    if (!(length(cross(normalize(view), normalize(c.up))) > 1e-4f))
      fail(child(path, "up"), "up must not be parallel to the view direction");
    scene_.camera = c;
  }

  void read_materials(const json& j, const std::string& path) {
    expect_object(j, path);
    for (const auto& item : j.items()) material_defs_[item.key()] = read_material(item.value(), child(path, item.key()), item.key());
  }

  // The material table's readers: each reads its key's value into `m`. Checks across keys
  // (defaults that depend on other keys, keys that need others) follow in read_material.
  void read_color(const json& v, const std::string& path, Material& m) { m.color = reflectance(v, path); }
  void read_texture(const json& v, const std::string& path, Material& m) {
    const std::filesystem::path file = existing_file(v, path, "texture");
    try {
      m.color_texture = std::make_shared<const Texture>(load_texture(file.string()));
    } catch (const InputError& e) {
      fail(path, e.what());
    }
  }
  float fraction(const json& v, const std::string& path) const { return number_in(v, path, 0, 1, false, false); }
  void read_diffuse(const json& v, const std::string& path, Material& m) { m.diffuse = fraction(v, path); }
  void read_specular(const json& v, const std::string& path, Material& m) { m.specular = fraction(v, path); }
  void read_transparent(const json& v, const std::string& path, Material& m) { m.transparent = fraction(v, path); }
  void read_translucent(const json& v, const std::string& path, Material& m) { m.translucent = fraction(v, path); }
  void read_glossy(const json& v, const std::string& path, Material& m) { m.glossy = fraction(v, path); }
  void read_glossy_color(const json& v, const std::string& path, Material& m) { m.glossy_color = reflectance(v, path); }
  // Past 10^6 the lobe is a mirror to float precision: `specular` says that better.
  void read_glossy_exponent(const json& v, const std::string& path, Material& m) {
    m.glossy_exponent = number_in(v, path, 0, 1e6, true, false);
  }
  void read_specular_color(const json& v, const std::string& path, Material& m) {
    m.specular_color = reflectance(v, path);
  }
  void read_transmission_color(const json& v, const std::string& path, Material& m) {
    m.transmission_color = reflectance(v, path);
  }
  void read_ior(const json& v, const std::string& path, Material& m) { m.ior = positive(v, path); }
  void read_emission(const json& v, const std::string& path, Material& m) { m.emission = color(v, path); }
  void read_two_sided(const json& v, const std::string& path, Material& m) { m.two_sided = boolean(v, path); }
  void read_absorption(const json& v, const std::string& path, Material& m) { m.absorption = reflectance(v, path); }
  void read_inner_dmax(const json& v, const std::string& path, Material& m) { m.inner_dmax = positive(v, path); }
  void read_translucency(const json& v, const std::string& path, Material& m) { m.translucency = fraction(v, path); }
  void read_alpha(const json& v, const std::string& path, Material& m) {
    const std::filesystem::path file = existing_file(v, path, "alpha texture");
    Texture t;
    try {
      t = load_texture(file.string());
    } catch (const InputError& e) {
      fail(path, e.what());
    }
    if (!t.has_alpha()) fail(path, "alpha texture has no alpha channel: " + file.string());
    m.alpha_texture = std::make_shared<const Texture>(std::move(t));
  }
  void read_alpha_mode(const json& v, const std::string& path, Material& m) {
    const std::string& mode = string(v, path);
    if (mode == "blend") m.alpha_mode = Material::AlphaMode::kBlend;
    else if (mode == "mask") m.alpha_mode = Material::AlphaMode::kMask;
    else fail(path, "unknown alpha_mode '" + mode + "' (choose mask, blend)");
  }
  void read_alpha_cutoff(const json& v, const std::string& path, Material& m) { m.alpha_cutoff = fraction(v, path); }

 public:
  // One row per Material field: its key, how the reader reads it, and its value as data. The
  // reader takes its key list from here and fingerprints (bake checkpoints) take the values, so
  // a field the format gains cannot be forgotten by either.
  struct MaterialField {
    const char* key;
    void (SceneReader::*read)(const json& value, const std::string& path, Material& m);  // null: not a scene key
    json (*value)(const Material& m);
    const Texture* (*texture)(const Material& m);  // texture fields: the texture, whose texels `value` leaves out
  };
  static std::span<const MaterialField> material_fields();

 private:
  Material read_material(const json& j, const std::string& path, const std::string& name) {
    std::vector<std::string> keys;
    for (const MaterialField& f : material_fields())
      if (f.read) keys.push_back(f.key);
    check_known_keys(j, path, keys, file_);
    Material m;
    m.name = name;
    for (const MaterialField& f : material_fields())
      if (const json* v = find(j, f.key); v && f.read) (this->*f.read)(*v, child(path, f.key), m);

    const float others = m.specular + m.transparent + m.translucent + m.glossy;
    if (!find(j, "diffuse")) m.diffuse = std::max(0.0f, 1.0f - others);
    if (m.diffuse + others > 1 + 1e-6) {
      std::ostringstream s;
      s << "lobe fractions diffuse + specular + transparent + translucent + glossy sum to " << (m.diffuse + others)
        << " (at most 1 allowed)";
      fail(path, s.str());
    }
    if (m.inner_dmax > 0 && m.translucent == 0)
      fail(child(path, "inner_dmax"), "inner obscurances need a translucent fraction > 0");
    if (m.translucency && m.inner_dmax > 0)
      fail(child(path, "translucency"),
           "translucency is the thin-card (leaf) model; a material with inner_dmax uses inner obscurances");
    if (find(j, "alpha_mode") && !m.alpha_texture)
      fail(child(path, "alpha_mode"), "alpha_mode needs an 'alpha' texture");
    if (find(j, "alpha_cutoff")) {
      if (!m.alpha_texture) fail(child(path, "alpha_cutoff"), "alpha_cutoff needs an 'alpha' texture");
      if (m.alpha_mode == Material::AlphaMode::kBlend)
        fail(child(path, "alpha_cutoff"), "alpha_cutoff applies to alpha_mode 'mask', not 'blend'");
    }
    return m;
  }

  // Index in scene.materials of a material named in the file, added on first use.
  uint32_t material_reference(const json& j, const std::string& path) {
    const std::string& name = string(j, path);
    if (const auto it = material_index_.find(name); it != material_index_.end()) return it->second;
    const auto def = material_defs_.find(name);
    if (def == material_defs_.end()) {
      std::vector<std::string> known;
      for (const auto& [n, m] : material_defs_) known.push_back(n);
      fail(path, unknown_name("material", name, known));
    }
    const uint32_t index = scene_.add_material(def->second);
    material_index_[name] = index;
    return index;
  }

  uint32_t default_material() {
    if (!default_material_) {
      Material m;
      m.name = "default";
      m.color = Rgb(0.8f);
      default_material_ = scene_.add_material(std::move(m));
    }
    return *default_material_;
  }

  // ---- transforms

  Transform read_transform(const json& j, const std::string& path) const {
    if (!j.is_array()) return read_transform_step(j, path);
    Transform t;
    for (size_t i = 0; i < j.size(); ++i) t = read_transform_step(j[i], child(path, i)) * t;  // listed order
    return t;
  }

  // One step: scale, then the rotations in list order, then translate; or a matrix on its own.
  Transform read_transform_step(const json& j, const std::string& path) const {
    check_known_keys(j, path, {"translate", "rotate", "scale", "matrix"}, file_);
    if (const json* m = find(j, "matrix")) {
      if (j.size() > 1)
        fail(child(path, "matrix"),
             "'matrix' cannot be combined with translate, rotate or scale in one transform (use a list of transforms)");
      return read_matrix(*m, child(path, "matrix"));
    }
    Transform t;
    if (const json* s = find(j, "scale")) {
      const std::string key = child(path, "scale");
      Vec3 v;
      if (s->is_array()) v = vec3(*s, key);
      else v = Vec3(1, 1, 1) * static_cast<float>(number(*s, key));
      if (v.x == 0 || v.y == 0 || v.z == 0) fail(key, "scale must not be zero");
      t = Transform::scale(v);
    }
    if (const json* r = find(j, "rotate")) {
      const std::string key = child(path, "rotate");
      if (r->is_array()) {
        for (size_t i = 0; i < r->size(); ++i) t = read_rotation((*r)[i], child(key, i)) * t;
      } else {
        t = read_rotation(*r, key) * t;
      }
    }
    if (const json* tr = find(j, "translate")) t = Transform::translate(vec3(*tr, child(path, "translate"))) * t;
    return t;
  }

  Transform read_rotation(const json& j, const std::string& path) const {
    check_known_keys(j, path, {"angle", "axis"}, file_);
    const float angle = static_cast<float>(number(require(j, path, "angle"), child(path, "angle")));
    const Vec3 axis = direction(require(j, path, "axis"), child(path, "axis"));
    return Transform::rotate(angle, axis);
  }

  Transform read_matrix(const json& j, const std::string& path) const {
    const auto v = numbers(j, path, {12, 16});
    if (v.size() == 16 && (v[12] != 0 || v[13] != 0 || v[14] != 0 || v[15] != 1))
      fail(path, "the last row of a 4x4 matrix must be 0 0 0 1 (projective transforms are not supported)");
    std::array<std::array<float, 4>, 3> rows{};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) rows[r][c] = static_cast<float>(v[4 * r + c]);
    const Transform t = Transform::from_rows(rows);
    const Vec3 c0(t.at(0, 0), t.at(1, 0), t.at(2, 0)), c1(t.at(0, 1), t.at(1, 1), t.at(2, 1)),
        c2(t.at(0, 2), t.at(1, 2), t.at(2, 2));
    const float det = dot(c0, cross(c1, c2));
    const float scale = length(c0) * length(c1) * length(c2);
    if (!(std::fabs(det) > 1e-9f * scale)) fail(path, "matrix is singular");
    return t;
  }

  // ---- shapes

  TriangleMesh read_quad(const json& j, const std::string& path) const {
    check_known_keys(j, path, {"corner", "edge_u", "edge_v"}, file_);
    const Vec3 corner = vec3(require(j, path, "corner"), child(path, "corner"));
    const Vec3 u = vec3(require(j, path, "edge_u"), child(path, "edge_u"));
    const Vec3 v = vec3(require(j, path, "edge_v"), child(path, "edge_v"));
    const float area = length(cross(u, v));
    if (!(area > 1e-6f * dot(u, u)) || !(area > 1e-6f * dot(v, v)) || !(area > 0))
      fail(path, "zero-area quad (edge_u and edge_v must be non-zero and not parallel)");
    return make_quad(corner, u, v);
  }

  TriangleMesh read_box(const json& j, const std::string& path) const {
    check_known_keys(j, path, {"min", "max"}, file_);
    const Vec3 lo = vec3(require(j, path, "min"), child(path, "min"));
    const Vec3 hi = vec3(require(j, path, "max"), child(path, "max"));
    if (!(lo.x < hi.x && lo.y < hi.y && lo.z < hi.z)) fail(child(path, "max"), "box max must exceed min on every axis");
    return make_box(lo, hi);
  }

  TriangleMesh read_sphere(const json& j, const std::string& path) const {
    check_known_keys(j, path, {"center", "radius", "segments", "inward"}, file_);
    const Vec3 center = vec3(require(j, path, "center"), child(path, "center"));
    const float radius = positive(require(j, path, "radius"), child(path, "radius"));
    int64_t segments = 64;
    if (const json* s = find(j, "segments")) {
      segments = integer(*s, child(path, "segments"));
      // 1024 segments are half a million triangles: finer than any sphere needs, and a bound
      // that keeps an 80-byte scene from asking for gigabytes.
      if (segments < 4 || segments > 1024) fail(child(path, "segments"), "segments must be in [4, 1024]");
    }
    const bool inward = find(j, "inward") ? boolean(j["inward"], child(path, "inward")) : false;
    const int lon = static_cast<int>(segments);
    return make_sphere(center, radius, lon, std::max(2, lon / 2), inward);
  }

  void read_object(const json& j, const std::string& path) {
    check_known_keys(j, path, {"name", "material", "transform", "mesh", "quad", "box", "sphere"}, file_);
    std::vector<std::string> kinds;
    for (const char* k : {"mesh", "quad", "box", "sphere"})
      if (find(j, k)) kinds.push_back(k);
    if (kinds.size() != 1)
      fail(path, kinds.empty() ? "object needs one of the keys mesh, quad, box, sphere"
                               : "object has both '" + kinds[0] + "' and '" + kinds[1] +
                                     "' (exactly one of mesh, quad, box, sphere allowed)");
    const std::string& kind = kinds[0];
    const std::string kind_path = child(path, kind);
    std::string name;
    if (const json* n = find(j, "name")) name = string(*n, child(path, "name"));
    Transform transform;
    if (const json* t = find(j, "transform")) transform = read_transform(*t, child(path, "transform"));

    if (kind == "mesh") {
      const std::filesystem::path file = existing_file(j["mesh"], kind_path, "mesh");
      MeshImportOptions options;
      options.transform = transform;
      if (const json* m = find(j, "material")) options.material_override = material_reference(*m, child(path, "material"));
      const size_t first = scene_.objects.size();
      const size_t added = import_mesh_file(file.string(), options, scene_);
      if (added == 0) scene_.warnings.add("mesh files without usable geometry", file.string());
      if (!name.empty()) {
        for (size_t i = first; i < scene_.objects.size(); ++i)
          scene_.objects[i].name = added == 1 ? name : name + "/" + scene_.objects[i].name;
      }
      targets_.objects.push_back({name.empty() ? file.stem().string() : name, path, first, added, transform, find(j, "transform")});
      return;
    }

    SceneObject object;
    object.name = name.empty() ? kind + " " + path : name;
    if (kind == "quad") object.mesh = read_quad(j[kind], kind_path);
    else if (kind == "box") object.mesh = read_box(j[kind], kind_path);
    else object.mesh = read_sphere(j[kind], kind_path);
    object.material = find(j, "material") ? material_reference(j["material"], child(path, "material")) : default_material();
    object.mesh.apply(transform);
    clean_mesh(object.mesh, file_ + " " + path, scene_.warnings);
    targets_.objects.push_back({object.name, path, scene_.objects.size(), 1, transform, find(j, "transform")});
    scene_.objects.push_back(std::move(object));
  }

  // ---- lights

  void read_light(const json& j, const std::string& path) {
    expect_object(j, path);
    const std::string& type = string(require(j, path, "type"), child(path, "type"));
    if (type == "point") {
      check_known_keys(j, path, {"type", "name", "position", "intensity"}, file_);
      PointLight l;
      l.position = vec3(require(j, path, "position"), child(path, "position"));
      l.intensity = color(require(j, path, "intensity"), child(path, "intensity"));
      l.name = light_name(j, path);
      if (!l.name.empty()) targets_.lights.push_back({l.name, path, AnimationTargets::Light::kPoint, scene_.point_lights.size()});
      scene_.point_lights.push_back(l);
    } else if (type == "directional") {
      check_known_keys(j, path, {"type", "name", "direction", "irradiance"}, file_);
      DirectionalLight l;
      l.direction = direction(require(j, path, "direction"), child(path, "direction"));
      l.irradiance = color(require(j, path, "irradiance"), child(path, "irradiance"));
      l.name = light_name(j, path);
      if (!l.name.empty()) targets_.lights.push_back({l.name, path, AnimationTargets::Light::kDirectional, scene_.directional_lights.size()});
      scene_.directional_lights.push_back(l);
    } else if (type == "area") {
      check_known_keys(j, path, {"type", "name", "quad", "emission", "color"}, file_);
      SceneObject object;
      object.name = find(j, "name") ? light_name(j, path) : "area light " + path;
      object.mesh = read_quad(require(j, path, "quad"), child(path, "quad"));
      Material m;
      m.name = object.name;
      m.color = find(j, "color") ? reflectance(j["color"], child(path, "color")) : Rgb(0.0f);
      m.emission = color(require(j, path, "emission"), child(path, "emission"));
      if (m.emission.is_black()) scene_.warnings.add("area lights with zero emission", file_ + " " + path);
      object.material = scene_.add_material(std::move(m));
      if (find(j, "name")) targets_.lights.push_back({object.name, path, AnimationTargets::Light::kArea, scene_.objects.size()});
      scene_.objects.push_back(std::move(object));
    } else {
      fail(child(path, "type"), "unknown light type '" + type + "' (expected one of: point, directional, area)");
    }
  }

  // A light's optional name; names are unique among lights, so tracks can find them.
  std::string light_name(const json& j, const std::string& path) const {
    const json* n = find(j, "name");
    if (!n) return "";
    const std::string& name = string(*n, child(path, "name"));
    if (name.empty()) fail(child(path, "name"), "light name is empty");
    for (const AnimationTargets::Light& l : targets_.lights)
      if (l.name == name) fail(child(path, "name"), "light name '" + name + "' is already used by " + l.path);
    return name;
  }

  std::filesystem::path base_dir_;
  Scene& scene_;
  AnimationTargets targets_;  // what the animation's tracks can name
  std::map<std::string, Material> material_defs_;
  std::map<std::string, uint32_t> material_index_;
  std::optional<uint32_t> default_material_;
};

json texture_value(const Texture* t) {
  if (!t) return nullptr;
  return {{"width", t->width()}, {"height", t->height()}, {"alpha", t->has_alpha()}};
}

// Rows in reading order; no reader depends on another (read_material checks keys against each
// other after all are read).
std::span<const SceneReader::MaterialField> SceneReader::material_fields() {
  static const MaterialField fields[] = {
      {"color", &SceneReader::read_color, [](const Material& m) { return to_json_array(m.color); }, nullptr},
      {"texture", &SceneReader::read_texture, [](const Material& m) { return texture_value(m.color_texture.get()); },
       [](const Material& m) { return m.color_texture.get(); }},
      {"diffuse", &SceneReader::read_diffuse, [](const Material& m) { return json(m.diffuse); }, nullptr},
      {"specular", &SceneReader::read_specular, [](const Material& m) { return json(m.specular); }, nullptr},
      {"transparent", &SceneReader::read_transparent, [](const Material& m) { return json(m.transparent); }, nullptr},
      {"translucent", &SceneReader::read_translucent, [](const Material& m) { return json(m.translucent); }, nullptr},
      {"glossy", &SceneReader::read_glossy, [](const Material& m) { return json(m.glossy); }, nullptr},
      {"glossy_color", &SceneReader::read_glossy_color, [](const Material& m) { return to_json_array(m.glossy_color); },
       nullptr},
      {"glossy_exponent", &SceneReader::read_glossy_exponent, [](const Material& m) { return json(m.glossy_exponent); },
       nullptr},
      {"specular_color", &SceneReader::read_specular_color,
       [](const Material& m) { return to_json_array(m.specular_color); }, nullptr},
      {"transmission_color", &SceneReader::read_transmission_color,
       [](const Material& m) { return to_json_array(m.transmission_color); }, nullptr},
      {"ior", &SceneReader::read_ior, [](const Material& m) { return json(m.ior); }, nullptr},
      {"emission", &SceneReader::read_emission, [](const Material& m) { return to_json_array(m.emission); }, nullptr},
      {"two_sided", &SceneReader::read_two_sided, [](const Material& m) { return json(m.two_sided); }, nullptr},
      {"absorption", &SceneReader::read_absorption, [](const Material& m) { return to_json_array(m.absorption); },
       nullptr},
      {"inner_dmax", &SceneReader::read_inner_dmax, [](const Material& m) { return json(m.inner_dmax); }, nullptr},
      {"translucency", &SceneReader::read_translucency,
       [](const Material& m) { return m.translucency ? json(*m.translucency) : json(nullptr); }, nullptr},
      {"alpha", &SceneReader::read_alpha, [](const Material& m) { return texture_value(m.alpha_texture.get()); },
       [](const Material& m) { return m.alpha_texture.get(); }},
      {"alpha_mode", &SceneReader::read_alpha_mode,
       [](const Material& m) { return json(m.alpha_mode == Material::AlphaMode::kBlend ? "blend" : "mask"); }, nullptr},
      {"alpha_cutoff", &SceneReader::read_alpha_cutoff, [](const Material& m) { return json(m.alpha_cutoff); },
       nullptr},
      // Set by mesh importers only (glTF's base colour alpha).
      {"alpha_factor", nullptr, [](const Material& m) { return json(m.alpha_factor); }, nullptr},
  };
  return fields;
}

// A field added to Material must get a row above (the reader and checkpoint fingerprints read
// the table); this catches the addition on the one ABI obscura is built for.
#if defined(__GLIBCXX__) && defined(__x86_64__)
static_assert(sizeof(Material) == 200, "Material changed: give its new field a row in material_fields()");
#endif

}  // namespace

std::vector<MaterialFieldValue> material_field_values(const Material& m) {
  std::vector<MaterialFieldValue> out;
  for (const SceneReader::MaterialField& f : SceneReader::material_fields())
    out.push_back({f.key, f.value(m), f.texture ? f.texture(m) : nullptr});
  return out;
}

Scene parse_scene_json_text(const std::string& text, const std::string& name_for_messages, const std::string& base_dir) {
  Scene scene;
  scene.source = name_for_messages;
  const json root = parse_document(text, name_for_messages);
  SceneReader(name_for_messages, base_dir.empty() ? std::filesystem::path(".") : std::filesystem::path(base_dir), scene)
      .read(root);
  return scene;
}

Scene parse_scene_json(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, "", "no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, "", "read error");
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parse_scene_json_text(text.str(), path, parent.string());
}

}  // namespace obscura
