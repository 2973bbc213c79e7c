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
#include "scene/mesh_import.h"

namespace obscura {
namespace {

using nlohmann::json;

// ---------------------------------------------------------------------------------------------
// Syntax: a SAX handler that builds the document, rejects duplicate keys and turns the parser's
// byte offset into a line and column.

std::string escape_pointer_token(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

std::string child(const std::string& path, const std::string& key) { return path + "/" + escape_pointer_token(key); }
std::string child(const std::string& path, size_t index) { return path + "/" + std::to_string(index); }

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

// "unknown material 'x' (did you mean 'y'?); known materials: ..." (`what` pluralised with an s).
std::string unknown_name(const std::string& what, const std::string& name, const std::vector<std::string>& known) {
  std::string list, best;
  size_t best_distance = 3;
  for (const std::string& n : known) {
    list += (list.empty() ? "" : ", ") + n;
    if (const size_t d = edit_distance(name, n); d < best_distance) best_distance = d, best = n;
  }
  return "unknown " + what + " '" + name + "'" + (best.empty() ? "" : " (did you mean '" + best + "'?)") +
         (list.empty() ? "; no " + what + "s are defined" : "; known " + what + "s: " + list);
}

class SceneReader {
 public:
  SceneReader(const std::string& file, std::filesystem::path base_dir, Scene& scene)
      : file_(file), base_dir_(std::move(base_dir)), scene_(scene) {}

  void read(const json& root) {
    if (!root.is_object()) fail("", "expected a JSON object at the top level, got " + std::string(root.type_name()));
    read_version(root);
    check_known_keys(root, "",
                     {"version", "camera", "materials", "objects", "lights", "animation", "render", "obscurance"}, file_);
    // The frame rate and range first: mesh files with their own animations convert their times
    // to frames with it.
    const json* animation = find(root, "animation");
    if (animation) read_frame_range(*animation, "/animation");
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
    if (animation) read_tracks(*animation, "/animation");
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
  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    throw InputError(file_, "key " + (path.empty() ? "/" : path), message);
  }
  static const json* find(const json& object, const char* key) {
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
  }
  const json& require(const json& object, const std::string& path, const char* key) const {
    const json* j = find(object, key);
    if (!j) fail(child(path, key), std::string("missing required key '") + key + "'");
    return *j;
  }
  void expect_object(const json& j, const std::string& path) const {
    if (!j.is_object()) fail(path, "expected an object, got " + std::string(j.type_name()));
  }
  void expect_array(const json& j, const std::string& path) const {
    if (!j.is_array()) fail(path, "expected an array, got " + std::string(j.type_name()));
  }

  double number(const json& j, const std::string& path) const {
    if (!j.is_number()) fail(path, "expected a number, got " + std::string(j.type_name()));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(path, "number must be finite");
    return v;
  }
  float number_in(const json& j, const std::string& path, double lo, double hi, bool open_lo, bool open_hi) const {
    const double v = number(j, path);
    if ((open_lo ? v <= lo : v < lo) || (open_hi ? v >= hi : v > hi)) {
      std::ostringstream range;
      range << (open_lo ? "(" : "[") << lo << ", " << hi << (open_hi ? ")" : "]");
      std::ostringstream got;
      got << v;
      fail(path, "value " + got.str() + " is outside " + range.str());
    }
    return static_cast<float>(v);
  }
  float positive(const json& j, const std::string& path) const {
    const double v = number(j, path);
    if (!(v > 0)) fail(path, "must be > 0");
    return static_cast<float>(v);
  }
  int64_t integer(const json& j, const std::string& path) const {
    if (!j.is_number_integer()) fail(path, "expected an integer, got " + std::string(j.is_number() ? "a fraction" : j.type_name()));
    if (j.is_number_unsigned() && j.get<uint64_t>() > static_cast<uint64_t>(INT64_MAX)) fail(path, "integer too large");
    return j.get<int64_t>();
  }
  bool boolean(const json& j, const std::string& path) const {
    if (!j.is_boolean()) fail(path, "expected true or false, got " + std::string(j.type_name()));
    return j.get<bool>();
  }
  const std::string& string(const json& j, const std::string& path) const {
    if (!j.is_string()) fail(path, "expected a string, got " + std::string(j.type_name()));
    return j.get_ref<const std::string&>();
  }
  std::vector<double> numbers(const json& j, const std::string& path, std::initializer_list<size_t> sizes) const {
    std::string expected;
    for (size_t n : sizes) expected += (expected.empty() ? "" : " or ") + std::to_string(n);
    if (!j.is_array()) fail(path, "expected an array of " + expected + " numbers, got " + std::string(j.type_name()));
    bool size_ok = false;
    for (size_t n : sizes) size_ok = size_ok || j.size() == n;
    if (!size_ok)
      fail(path, "expected an array of " + expected + " numbers, got " + std::to_string(j.size()) + " element" +
                     (j.size() == 1 ? "" : "s"));
    std::vector<double> out;
    for (size_t i = 0; i < j.size(); ++i) out.push_back(number(j[i], child(path, i)));
    return out;
  }
  Vec3 vec3(const json& j, const std::string& path) const {
    const auto v = numbers(j, path, {3});
    return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
  }
  Vec3 direction(const json& j, const std::string& path) const {
    const Vec3 v = vec3(j, path);
    if (!(length(v) > 0)) fail(path, "direction must not be zero");
    return normalize(v);
  }
  // Colours (reflectances, radiances, intensities): finite and >= 0.
  Rgb color(const json& j, const std::string& path) const {
    const auto v = numbers(j, path, {3});
    for (size_t i = 0; i < 3; ++i)
      if (v[i] < 0) fail(child(path, i), "colour components must be >= 0");
    return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
  }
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

    const float others = m.specular + m.transparent + m.translucent;
    if (!find(j, "diffuse")) m.diffuse = std::max(0.0f, 1.0f - others);
    if (m.diffuse + others > 1 + 1e-6) {
      std::ostringstream s;
      s << "lobe fractions diffuse + specular + transparent + translucent sum to " << (m.diffuse + others)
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
      objects_.push_back({name.empty() ? file.stem().string() : name, path, first, added, transform, find(j, "transform")});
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
    objects_.push_back({object.name, path, scene_.objects.size(), 1, transform, find(j, "transform")});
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
      if (!l.name.empty()) lights_.push_back({l.name, path, LightRef::kPoint, scene_.point_lights.size()});
      scene_.point_lights.push_back(l);
    } else if (type == "directional") {
      check_known_keys(j, path, {"type", "name", "direction", "irradiance"}, file_);
      DirectionalLight l;
      l.direction = direction(require(j, path, "direction"), child(path, "direction"));
      l.irradiance = color(require(j, path, "irradiance"), child(path, "irradiance"));
      l.name = light_name(j, path);
      if (!l.name.empty()) lights_.push_back({l.name, path, LightRef::kDirectional, scene_.directional_lights.size()});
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
      if (find(j, "name")) lights_.push_back({object.name, path, LightRef::kArea, scene_.objects.size()});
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
    for (const LightRef& l : lights_)
      if (l.name == name) fail(child(path, "name"), "light name '" + name + "' is already used by " + l.path);
    return name;
  }

  // ---- animation (the tracks in animation_json below)

  void read_frame_range(const json& j, const std::string& path);
  void read_tracks(const json& j, const std::string& path);
  void read_track(const json& j, const std::string& path);
  void read_object_track(const json& j, const std::string& path, size_t object_entry, std::initializer_list<const char*> extra);
  void read_camera_track(const json& j, const std::string& path);
  void read_light_track(const json& j, const std::string& path);
  template <class T, class ReadValue, class ReadTangent>
  KeyframeTrack<T> read_keys(const json& j, const std::string& path, ReadValue value, ReadTangent tangent) const;
  KeyframeTrack<Vec3> read_vec3_keys(const json& j, const std::string& path) const;
  KeyframeTrack<Vec3> read_color_keys(const json& j, const std::string& path) const;
  KeyframeTrack<Vec3> read_direction_keys(const json& j, const std::string& path) const;
  KeyframeTrack<Vec3> read_scale_keys(const json& j, const std::string& path) const;
  KeyframeTrack<Quat> read_rotation_keys(const json& j, const std::string& path) const;
  Quat read_quaternion(const json& j, const std::string& path) const;
  Vec3 read_scale_value(const json& j, const std::string& path) const;
  void read_rest_channels(const json* transform, const std::string& path, AnimationNode& node) const;

  // A JSON object (all the scene objects it made) and a named light, as tracks name them.
  struct ObjectRef {
    std::string name;
    std::string path;
    size_t first, count;     // its scene objects
    Transform transform;     // what was applied to them
    const json* transform_json;
  };
  struct LightRef {
    std::string name;
    std::string path;
    enum Kind { kPoint, kDirectional, kArea } kind;
    size_t index;  // in point_lights, directional_lights, or objects (area)
  };

  const std::string& file_;
  std::filesystem::path base_dir_;
  Scene& scene_;
  std::vector<ObjectRef> objects_;
  std::vector<LightRef> lights_;
  std::map<std::string, std::string> tracked_;  // what has a track -> the track's key path
  std::map<std::string, Material> material_defs_;
  std::map<std::string, uint32_t> material_index_;
  std::optional<uint32_t> default_material_;
};

// ---------------------------------------------------------------------------------------------
// The animation block (docs/scene-format.md, "Animation").

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void SceneReader::read_frame_range(const json& j, const std::string& path) {
  expect_object(j, path);
  check_known_keys(j, path, {"fps", "frames", "tracks"}, file_);
  Animation a;
  if (const json* fps = find(j, "fps")) a.fps = positive(*fps, child(path, "fps"));
  const std::string frames_path = child(path, "frames");
  const json& frames = require(j, path, "frames");
  if (!frames.is_array() || frames.size() != 2) fail(frames_path, "expected [first, last] (two integers)");
  const int64_t first = integer(frames[0], child(frames_path, 0)), last = integer(frames[1], child(frames_path, 1));
  constexpr int64_t kLimit = 1'000'000;  // frames are ints everywhere; a million is hours of film
  if (std::abs(first) > kLimit || std::abs(last) > kLimit) fail(frames_path, "frames must lie in [-1000000, 1000000]");
  if (!(last > first))
    fail(frames_path, "empty frame range: last (" + std::to_string(last) + ") must exceed first (" +
                          std::to_string(first) + ")");
  a.first_frame = static_cast<int>(first);
  a.last_frame = static_cast<int>(last);
  scene_.animation = std::move(a);
}

template <class T, class ReadValue, class ReadTangent>
KeyframeTrack<T> SceneReader::read_keys(const json& j, const std::string& path, ReadValue value,
                                        ReadTangent tangent) const {
  expect_object(j, path);
  check_known_keys(j, path, {"times", "values", "interpolation", "in_tangents", "out_tangents"}, file_);
  KeyframeTrack<T> track;
  const std::string times_path = child(path, "times");
  const json& times = require(j, path, "times");
  expect_array(times, times_path);
  if (times.empty()) fail(times_path, "empty track: a track needs at least one key");
  for (size_t i = 0; i < times.size(); ++i) {
    const double t = number(times[i], child(times_path, i));
    if (i > 0 && !(t > track.times.back()))
      fail(child(times_path, i), "times must be strictly increasing (" + number_text(t) + " follows " +
                                     number_text(track.times.back()) + ")");
    track.times.push_back(t);
  }
  if (const json* ip = find(j, "interpolation")) {
    const std::string& name = string(*ip, child(path, "interpolation"));
    if (name == "linear") track.interpolation = Interpolation::kLinear;
    else if (name == "step") track.interpolation = Interpolation::kStep;
    else if (name == "cubicspline") track.interpolation = Interpolation::kCubicSpline;
    else fail(child(path, "interpolation"), unknown_name("interpolation", name, {"linear", "step", "cubicspline"}));
  }
  const auto read_list = [&](const char* key, const auto& read, std::vector<T>& out) {
    const std::string list_path = child(path, key);
    const json& list = require(j, path, key);
    expect_array(list, list_path);
    if (list.size() != track.times.size())
      fail(list_path, std::to_string(list.size()) + " " + key + " for " + std::to_string(track.times.size()) +
                          " times (one per time)");
    for (size_t i = 0; i < list.size(); ++i) out.push_back(read(list[i], child(list_path, i)));
  };
  read_list("values", value, track.values);
  if (track.interpolation == Interpolation::kCubicSpline) {
    read_list("in_tangents", tangent, track.in_tangents);
    read_list("out_tangents", tangent, track.out_tangents);
  } else {
    for (const char* key : {"in_tangents", "out_tangents"})
      if (find(j, key)) fail(child(path, key), "tangents apply to interpolation 'cubicspline' only");
  }
  return track;
}

KeyframeTrack<Vec3> SceneReader::read_vec3_keys(const json& j, const std::string& path) const {
  const auto v = [this](const json& x, const std::string& p) { return vec3(x, p); };
  return read_keys<Vec3>(j, path, v, v);
}
KeyframeTrack<Vec3> SceneReader::read_color_keys(const json& j, const std::string& path) const {
  return read_keys<Vec3>(
      j, path,
      [this](const json& x, const std::string& p) {
        const Rgb c = color(x, p);
        return Vec3(c.r, c.g, c.b);
      },
      [this](const json& x, const std::string& p) { return vec3(x, p); });
}
KeyframeTrack<Vec3> SceneReader::read_direction_keys(const json& j, const std::string& path) const {
  return read_keys<Vec3>(
      j, path, [this](const json& x, const std::string& p) { return direction(x, p); },
      [this](const json& x, const std::string& p) { return vec3(x, p); });
}
Vec3 SceneReader::read_scale_value(const json& j, const std::string& path) const {
  const Vec3 v = j.is_array() ? vec3(j, path) : Vec3(1, 1, 1) * static_cast<float>(number(j, path));
  if (v.x == 0 || v.y == 0 || v.z == 0) fail(path, "scale must not be zero");
  return v;
}
KeyframeTrack<Vec3> SceneReader::read_scale_keys(const json& j, const std::string& path) const {
  return read_keys<Vec3>(
      j, path, [this](const json& x, const std::string& p) { return read_scale_value(x, p); },
      [this](const json& x, const std::string& p) { return vec3(x, p); });
}

// [x, y, z, w] (glTF's order; normalised) or {"angle": degrees, "axis": direction}.
Quat SceneReader::read_quaternion(const json& j, const std::string& path) const {
  if (j.is_object()) {
    check_known_keys(j, path, {"angle", "axis"}, file_);
    const float angle = static_cast<float>(number(require(j, path, "angle"), child(path, "angle")));
    return Quat::from_axis_angle(angle, direction(require(j, path, "axis"), child(path, "axis")));
  }
  const auto v = numbers(j, path, {4});
  const Quat q{static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]), static_cast<float>(v[3])};
  if (!(length(q) > 1e-12f)) fail(path, "zero quaternion (not a rotation)");
  return normalize(q);
}
KeyframeTrack<Quat> SceneReader::read_rotation_keys(const json& j, const std::string& path) const {
  return read_keys<Quat>(
      j, path, [this](const json& x, const std::string& p) { return read_quaternion(x, p); },
      [this](const json& x, const std::string& p) {
        const auto v = numbers(x, p, {4});
        return Quat{static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]),
                    static_cast<float>(v[3])};
      });
}

// The channels a track replaces come from the object's own `transform`, which must therefore be
// one step of scale, rotate and translate.
void SceneReader::read_rest_channels(const json* transform, const std::string& path, AnimationNode& node) const {
  if (!transform) return;
  const json* step = transform;
  if (transform->is_array()) {
    if (transform->size() != 1)
      fail(path, "an animated object's transform must be one step of scale, rotate and translate (not a list): "
                 "its track replaces those channels");
    step = &(*transform)[0];
  }
  if (find(*step, "matrix"))
    fail(path, "an animated object's transform cannot be a matrix: its track replaces scale, rotate and translate");
  const std::string step_path = transform->is_array() ? child(path, 0) : path;
  if (const json* sc = find(*step, "scale")) node.rest_scale = read_scale_value(*sc, child(step_path, "scale"));
  if (const json* r = find(*step, "rotate")) {
    const std::string key = child(step_path, "rotate");
    if (r->is_array()) {
      for (size_t i = 0; i < r->size(); ++i) node.rest_rotate = read_quaternion((*r)[i], child(key, i)) * node.rest_rotate;
    } else {
      node.rest_rotate = read_quaternion(*r, key);
    }
  }
  if (const json* t = find(*step, "translate")) node.rest_translate = vec3(*t, child(step_path, "translate"));
}

void SceneReader::read_tracks(const json& j, const std::string& path) {
  const json* tracks = find(j, "tracks");
  if (!tracks) return;
  const std::string tracks_path = child(path, "tracks");
  expect_array(*tracks, tracks_path);
  if (tracks->empty()) fail(tracks_path, "empty list of tracks (leave 'tracks' out for none)");
  for (size_t i = 0; i < tracks->size(); ++i) read_track((*tracks)[i], child(tracks_path, i));
}

void SceneReader::read_track(const json& j, const std::string& path) {
  expect_object(j, path);
  std::vector<std::string> targets;
  for (const char* k : {"object", "light", "camera"})
    if (find(j, k)) targets.push_back(k);
  if (targets.size() != 1)
    fail(path, targets.empty() ? "a track needs one of the keys object, light, camera"
                               : "a track has both '" + targets[0] + "' and '" + targets[1] + "' (one target per track)");
  const auto once = [&](const std::string& what) {
    const auto [it, fresh] = tracked_.emplace(what, path);
    if (!fresh) fail(path, "a second track for " + what + " (the first is " + it->second + "): one track per target");
  };
  if (targets[0] == "camera") {
    once("the camera");
    read_camera_track(j, path);
    return;
  }
  if (targets[0] == "light") {
    read_light_track(j, path);
    return;
  }
  const std::string& name = string(j["object"], child(path, "object"));
  std::vector<size_t> matches;
  std::vector<std::string> names;
  for (size_t i = 0; i < objects_.size(); ++i) {
    if (objects_[i].name == name) matches.push_back(i);
    names.push_back(objects_[i].name);
  }
  if (matches.empty()) fail(child(path, "object"), unknown_name("object", name, names));
  if (matches.size() > 1)
    fail(child(path, "object"), "object name '" + name + "' is used by " + objects_[matches[0]].path + " and " +
                                    objects_[matches[1]].path + ": give animated objects distinct names");
  once("object '" + name + "'");
  read_object_track(j, path, matches[0], {"object"});
}

void SceneReader::read_object_track(const json& j, const std::string& path, size_t entry,
                                    std::initializer_list<const char*> extra) {
  std::vector<std::string> keys(extra.begin(), extra.end());
  for (const char* k : {"translate", "rotate", "scale"}) keys.push_back(k);
  check_known_keys(j, path, keys, file_);
  const ObjectRef& o = objects_[entry];
  Animation& a = *scene_.animation;
  if (a.object_node.size() < scene_.objects.size()) a.object_node.resize(scene_.objects.size());
  // Objects from a mesh file with animations of its own already hang on a node holding their
  // JSON transform (mesh_import.cpp); the track animates that node. Others get a node here.
  std::optional<size_t> node = a.object_node[o.first];
  if (node)
    while (a.nodes[*node].parent) node = a.nodes[*node].parent;
  else {
    node = a.nodes.size();
    a.nodes.push_back({});
    a.nodes.back().rest = o.transform;
    for (size_t i = o.first; i < o.first + o.count; ++i) a.object_node[i] = node;
  }
  AnimationNode& n = a.nodes[*node];
  read_rest_channels(o.transform_json, child(o.path, "transform"), n);
  bool any = false;
  if (const json* t = find(j, "translate")) n.translate = read_vec3_keys(*t, child(path, "translate")), any = true;
  if (const json* r = find(j, "rotate")) n.rotate = read_rotation_keys(*r, child(path, "rotate")), any = true;
  if (const json* s = find(j, "scale")) n.scale = read_scale_keys(*s, child(path, "scale")), any = true;
  if (!any && keys.size() == 4) fail(path, "empty track: give at least one of translate, rotate, scale");
}

void SceneReader::read_camera_track(const json& j, const std::string& path) {
  check_known_keys(j, path, {"camera"}, file_);
  const std::string cpath = child(path, "camera");
  const json& c = j["camera"];
  expect_object(c, cpath);
  check_known_keys(c, cpath, {"position", "look_at", "up", "fov"}, file_);
  if (c.empty()) fail(cpath, "empty track: give at least one of position, look_at, up, fov");
  CameraTracks& t = scene_.animation->camera;
  if (const json* k = find(c, "position")) t.position = read_vec3_keys(*k, child(cpath, "position"));
  if (const json* k = find(c, "look_at")) t.look_at = read_vec3_keys(*k, child(cpath, "look_at"));
  if (const json* k = find(c, "up")) t.up = read_direction_keys(*k, child(cpath, "up"));
  if (const json* k = find(c, "fov")) {
    t.fov = read_keys<float>(
        *k, child(cpath, "fov"),
        [this](const json& x, const std::string& p) { return number_in(x, p, 0, 180, true, true); },
        [this](const json& x, const std::string& p) { return static_cast<float>(number(x, p)); });
  }
}

void SceneReader::read_light_track(const json& j, const std::string& path) {
  const std::string& name = string(j["light"], child(path, "light"));
  const LightRef* light = nullptr;
  std::vector<std::string> names;
  for (const LightRef& l : lights_) {
    if (l.name == name) light = &l;
    names.push_back(l.name);
  }
  if (!light) fail(child(path, "light"), unknown_name("light", name, names) + " (lights need a 'name' to be animated)");
  const auto [it, fresh] = tracked_.emplace("light '" + name + "'", path);
  if (!fresh) fail(path, "a second track for light '" + name + "' (the first is " + it->second + "): one track per target");
  Animation& a = *scene_.animation;
  if (light->kind == LightRef::kPoint) {
    check_known_keys(j, path, {"light", "position", "intensity"}, file_);
    PointLightTracks t;
    t.light = light->index;
    if (const json* k = find(j, "position")) t.position = read_vec3_keys(*k, child(path, "position"));
    if (const json* k = find(j, "intensity")) t.intensity = read_color_keys(*k, child(path, "intensity"));
    if (t.position.empty() && t.intensity.empty()) fail(path, "empty track: give position or intensity");
    a.point_lights.push_back(std::move(t));
  } else if (light->kind == LightRef::kDirectional) {
    check_known_keys(j, path, {"light", "direction", "irradiance"}, file_);
    DirectionalLightTracks t;
    t.light = light->index;
    if (const json* k = find(j, "direction")) t.direction = read_direction_keys(*k, child(path, "direction"));
    if (const json* k = find(j, "irradiance")) t.irradiance = read_color_keys(*k, child(path, "irradiance"));
    if (t.direction.empty() && t.irradiance.empty()) fail(path, "empty track: give direction or irradiance");
    a.directional_lights.push_back(std::move(t));
  } else {
    // An area light is an emissive quad object: its transform channels as an object's.
    objects_.push_back({name, light->path, light->index, 1, Transform(), nullptr});
    check_known_keys(j, path, {"light", "emission", "translate", "rotate", "scale"}, file_);
    if (const json* k = find(j, "emission")) a.emissions.push_back({light->index, read_color_keys(*k, child(path, "emission"))});
    const bool moves = find(j, "translate") || find(j, "rotate") || find(j, "scale");
    if (!moves && !find(j, "emission")) fail(path, "empty track: give emission, translate, rotate or scale");
    if (moves) read_object_track(j, path, objects_.size() - 1, {"light", "emission"});
    objects_.pop_back();
  }
}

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
static_assert(sizeof(Material) == 184, "Material changed: give its new field a row in material_fields()");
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
