#include "scene/ply_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <set>

#include "core/error.h"

namespace obscura {
namespace {

enum class Type : uint8_t { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

std::optional<Type> parse_type(std::string_view name) {
  static constexpr std::pair<std::string_view, Type> kNames[] = {
      {"char", Type::kInt8},     {"int8", Type::kInt8},      {"uchar", Type::kUint8},   {"uint8", Type::kUint8},
      {"short", Type::kInt16},   {"int16", Type::kInt16},    {"ushort", Type::kUint16}, {"uint16", Type::kUint16},
      {"int", Type::kInt32},     {"int32", Type::kInt32},    {"uint", Type::kUint32},   {"uint32", Type::kUint32},
      {"float", Type::kFloat32}, {"float32", Type::kFloat32}, {"double", Type::kFloat64}, {"float64", Type::kFloat64}};
  for (const auto& [n, t] : kNames)
    if (n == name) return t;
  return std::nullopt;
}

size_t size_of(Type t) {
  switch (t) {
    case Type::kInt8: case Type::kUint8: return 1;
    case Type::kInt16: case Type::kUint16: return 2;
    case Type::kInt32: case Type::kUint32: case Type::kFloat32: return 4;
    case Type::kFloat64: return 8;
  }
  return 1;
}

bool is_integer(Type t) { return t != Type::kFloat32 && t != Type::kFloat64; }

// What a property is used for; everything else is read and dropped.
enum class Role : uint8_t { kIgnore, kX, kY, kZ, kNx, kNy, kNz, kU, kV, kIndices, kTexcoords };

struct Property {
  std::string name;
  Type type = Type::kFloat32;  // of the items, for a list
  bool list = false;
  Type count_type = Type::kUint8;
  Role role = Role::kIgnore;
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> properties;
  size_t line = 0;  // of its `element` line, for messages
};

enum class Format { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

struct Header {
  Format format = Format::kAscii;
  std::vector<Element> elements;
  std::string texture_file;
  size_t data_offset = 0;  // first byte after the end_header line
  size_t data_line = 0;    // the line number there (ascii messages)
};

// Header text shown in messages: at most 40 characters, non-printable bytes as '?'.
std::string printable(std::string_view s) {
  std::string out;
  for (char c : s.substr(0, 40)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  if (s.size() > 40) out += "...";
  return out;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> tokens;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

uint64_t saturating_mul(uint64_t a, uint64_t b) {
  return b != 0 && a > std::numeric_limits<uint64_t>::max() / b ? std::numeric_limits<uint64_t>::max() : a * b;
}
uint64_t saturating_add(uint64_t a, uint64_t b) {
  return a > std::numeric_limits<uint64_t>::max() - b ? std::numeric_limits<uint64_t>::max() : a + b;
}

// Assigns the roles obscura reads; throws for a vertex element without scalar x, y, z or a face
// element without a vertex index list.
void assign_roles(Element& e, const std::string& file) {
  const std::string where = "line " + std::to_string(e.line);
  const auto find = [&](std::initializer_list<std::string_view> names) -> Property* {
    for (std::string_view n : names)
      for (Property& p : e.properties)
        if (p.name == n) return &p;
    return nullptr;
  };
  const auto scalar = [&](Property* p, Role role) {
    if (!p) return false;
    if (p->list) throw InputError(file, where, "property '" + p->name + "' of element '" + e.name + "' must not be a list");
    p->role = role;
    return true;
  };
  if (e.name == "vertex") {
    for (const auto& [name, role] : {std::pair{"x", Role::kX}, {"y", Role::kY}, {"z", Role::kZ}})
      if (!scalar(find({name}), role))
        throw InputError(file, where, "element 'vertex' has no property '" + std::string(name) + "'");
    Property *nx = find({"nx"}), *ny = find({"ny"}), *nz = find({"nz"});
    if (nx && ny && nz) scalar(nx, Role::kNx), scalar(ny, Role::kNy), scalar(nz, Role::kNz);
    for (const auto& [u, v] : {std::pair{"u", "v"}, {"s", "t"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}}) {
      Property *pu = find({u}), *pv = find({v});
      if (pu && pv) {
        scalar(pu, Role::kU), scalar(pv, Role::kV);
        break;
      }
    }
  } else if (e.name == "face" || e.name == "tristrips") {
    Property* indices = find({"vertex_indices", "vertex_index"});
    if (!indices) throw InputError(file, where, "element '" + e.name + "' has no property 'vertex_indices'");
    if (!indices->list) throw InputError(file, where, "property '" + indices->name + "' must be a list");
    indices->role = Role::kIndices;
    if (Property* t = find({"texcoord"}); t && t->list && e.name == "face") t->role = Role::kTexcoords;
  }
}

Header parse_header(std::string_view bytes, const std::string& file) {
  Header h;
  size_t pos = 0, line_number = 0;
  bool have_format = false, ended = false;
  std::set<std::string> element_names;
  std::set<std::string> property_names;  // of the current element
  while (pos < bytes.size() && !ended) {
    const size_t end = std::min(bytes.find('\n', pos), bytes.size());
    std::string_view line = bytes.substr(pos, end - pos);
    pos = std::min(end + 1, bytes.size());
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string where = "line " + std::to_string(line_number);
    const std::vector<std::string_view> t = split(line);
    if (line_number == 1) {
      if (t.size() != 1 || t[0] != "ply") throw InputError(file, where, "not a PLY file (the first line is not 'ply')");
      continue;
    }
    if (t.empty()) continue;
    const std::string_view keyword = t[0];
    if (keyword == "comment" || keyword == "obj_info") {
      if (keyword == "comment" && t.size() >= 2 && t[1] == "TextureFile") {
        const size_t at = line.find("TextureFile") + std::strlen("TextureFile");
        std::string_view name = line.substr(at);
        while (!name.empty() && (name.front() == ' ' || name.front() == '\t')) name.remove_prefix(1);
        while (!name.empty() && (name.back() == ' ' || name.back() == '\t')) name.remove_suffix(1);
        h.texture_file = std::string(name);
      }
    } else if (keyword == "format") {
      if (have_format) throw InputError(file, where, "a second 'format' line");
      if (t.size() != 3) throw InputError(file, where, "expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      if (t[1] == "ascii") h.format = Format::kAscii;
      else if (t[1] == "binary_little_endian") h.format = Format::kBinaryLittleEndian;
      else if (t[1] == "binary_big_endian") h.format = Format::kBinaryBigEndian;
      else throw InputError(file, where, "unknown PLY format '" + printable(t[1]) + "' (ascii, binary_little_endian, binary_big_endian)");
      if (t[2] != "1.0" && t[2] != "1") throw InputError(file, where, "unsupported PLY version '" + printable(t[2]) + "' (1.0)");
      have_format = true;
    } else if (keyword == "element") {
      if (!have_format) throw InputError(file, where, "'element' before the 'format' line");
      if (t.size() != 3) throw InputError(file, where, "expected 'element NAME COUNT'");
      Element e;
      e.name = std::string(t[1]);
      e.line = line_number;
      const auto [end_ptr, ec] = std::from_chars(t[2].data(), t[2].data() + t[2].size(), e.count);
      if (ec != std::errc() || end_ptr != t[2].data() + t[2].size())
        throw InputError(file, where, "element count '" + printable(t[2]) + "' is not a non-negative integer below 2^64");
      if ((e.name == "vertex" || e.name == "face") && !element_names.insert(e.name).second)
        throw InputError(file, where, "a second '" + e.name + "' element");
      h.elements.push_back(std::move(e));
      property_names.clear();
    } else if (keyword == "property") {
      if (h.elements.empty()) throw InputError(file, where, "'property' before any 'element'");
      Property p;
      if (t.size() == 5 && t[1] == "list") {
        const auto count_type = parse_type(t[2]), item_type = parse_type(t[3]);
        if (!count_type || !is_integer(*count_type))
          throw InputError(file, where, "list count type '" + printable(t[2]) + "' is not an integer type");
        if (!item_type) throw InputError(file, where, "unknown property type '" + printable(t[3]) + "'");
        p.list = true, p.count_type = *count_type, p.type = *item_type, p.name = std::string(t[4]);
      } else if (t.size() == 3 && t[1] != "list") {
        const auto type = parse_type(t[1]);
        if (!type) throw InputError(file, where, "unknown property type '" + printable(t[1]) + "'");
        p.type = *type, p.name = std::string(t[2]);
      } else {
        throw InputError(file, where, "expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'");
      }
      if (!property_names.insert(p.name).second)
        throw InputError(file, where, "property '" + printable(p.name) + "' declared twice");
      h.elements.back().properties.push_back(std::move(p));
    } else if (keyword == "end_header") {
      if (t.size() != 1) throw InputError(file, where, "unexpected text after 'end_header'");
      ended = true;
    } else {
      throw InputError(file, where, "unknown header line '" + printable(keyword) + "'");
    }
  }
  if (!ended) throw InputError(file, "line " + std::to_string(line_number), "the header has no 'end_header' line");
  if (!have_format) throw InputError(file, "line 2", "no 'format' line");
  h.data_offset = pos;
  h.data_line = line_number + 1;
  for (Element& e : h.elements) assign_roles(e, file);
  return h;
}

// Every declared count against the bytes after the header: in binary each item needs its scalars
// and list counts; in ascii every value needs a character and a separator. Refused before any
// allocation, so a lying header costs nothing.
void check_declared_sizes(const Header& h, size_t data_bytes, const std::string& file) {
  const bool ascii = h.format == Format::kAscii;
  uint64_t needed = 0;
  for (const Element& e : h.elements) {
    uint64_t per_item = 0;
    for (const Property& p : e.properties) per_item += ascii ? 2 : size_of(p.list ? p.count_type : p.type);
    const std::string where = "line " + std::to_string(e.line);
    if (e.count > 0 && per_item == 0)
      throw InputError(file, where, "element '" + printable(e.name) + "' declares " + std::to_string(e.count) +
                                        " items but no properties");
    if (e.name == "vertex" && e.count >= std::numeric_limits<uint32_t>::max())
      throw InputError(file, where, "more than 2^32 - 2 vertices");
    const uint64_t bytes = saturating_mul(e.count, per_item);
    needed = saturating_add(needed, bytes);
    if (needed > data_bytes + (ascii ? 1 : 0))
      throw InputError(file, where,
                       "the header declares " + std::to_string(e.count) + " '" + printable(e.name) +
                           "' items, which need at least " + std::to_string(bytes) + " bytes, but only " +
                           std::to_string(data_bytes) + " bytes follow the header");
  }
}

// Values of the data section in order, as doubles (every PLY type converts exactly).
class DataReader {
 public:
  DataReader(std::string_view bytes, const Header& h, const std::string& file)
      : data_(bytes.substr(h.data_offset)), offset_(h.data_offset), format_(h.format), line_(h.data_line), file_(file) {}

  void set_item(const Element* e, uint64_t item) { element_ = e, item_ = item; }

  double read(Type t) { return format_ == Format::kAscii ? read_ascii() : read_binary(t); }

  // A list's length: a non-negative integer whose items fit in what is left of the file.
  uint64_t read_count(const Property& p) {
    const double n = read(p.count_type);
    if (!(n >= 0) || n != std::floor(n)) fail("list length " + std::to_string(n) + " is not a non-negative integer");
    const uint64_t per_item = format_ == Format::kAscii ? 2 : size_of(p.type);
    const uint64_t left = format_ == Format::kAscii ? data_.size() - pos_ + 1 : data_.size() - pos_;
    if (n > double(left / per_item))
      fail("list of " + (n < 1e19 ? std::to_string(uint64_t(n)) : std::to_string(n)) + " items does not fit in the " +
           std::to_string(data_.size() - pos_) + " bytes left");
    return uint64_t(n);
  }

  void skip(Type t, uint64_t n) {
    if (format_ != Format::kAscii) {
      if (n > (data_.size() - pos_) / size_of(t)) fail("the file ends early");
      pos_ += n * size_of(t);
      return;
    }
    for (uint64_t i = 0; i < n; ++i) read_ascii();
  }

  [[noreturn]] void fail(const std::string& message) const {
    std::string in;
    if (element_)
      in = " (in element '" + printable(element_->name) + "' " + std::to_string(item_) + " of " +
           std::to_string(element_->count) + ")";
    const std::string where =
        format_ == Format::kAscii ? "line " + std::to_string(line_) : "byte " + std::to_string(offset_ + pos_);
    throw InputError(file_, where, message + in);
  }

 private:
  double read_binary(Type t) {
    const size_t n = size_of(t);
    if (data_.size() - pos_ < n) fail("the file ends early");
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, n);
    pos_ += n;
    if (format_ == Format::kBinaryBigEndian) std::reverse(b, b + n);
    switch (t) {
      case Type::kInt8: return double(int8_t(b[0]));
      case Type::kUint8: return double(b[0]);
      case Type::kInt16: { int16_t v; std::memcpy(&v, b, 2); return v; }
      case Type::kUint16: { uint16_t v; std::memcpy(&v, b, 2); return v; }
      case Type::kInt32: { int32_t v; std::memcpy(&v, b, 4); return v; }
      case Type::kUint32: { uint32_t v; std::memcpy(&v, b, 4); return v; }
      case Type::kFloat32: { float v; std::memcpy(&v, b, 4); return v; }
      case Type::kFloat64: { double v; std::memcpy(&v, b, 8); return v; }
    }
    return 0;
  }

  double read_ascii() {
    while (pos_ < data_.size() && is_space(data_[pos_])) line_ += data_[pos_++] == '\n';
    const size_t start = pos_;
    while (pos_ < data_.size() && !is_space(data_[pos_])) ++pos_;
    if (pos_ == start) fail("the file ends early");
    std::string_view token = data_.substr(start, pos_ - start);
    if (token.size() > 1 && token[0] == '+') token.remove_prefix(1);
    double v = 0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    // Out-of-range values (1e999) read as infinities; the mesh cleaning skips what they touch.
    if (ec == std::errc::result_out_of_range && end == token.data() + token.size())
      return token[0] == '-' ? -HUGE_VAL : HUGE_VAL;
    if (ec != std::errc() || end != token.data() + token.size()) fail("'" + printable(token) + "' is not a number");
    return v;
  }

  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

  std::string_view data_;  // the data section
  size_t offset_;          // of the data section in the file, for messages
  Format format_;
  size_t pos_ = 0;
  size_t line_;
  const std::string& file_;
  const Element* element_ = nullptr;
  uint64_t item_ = 0;
};

constexpr uint32_t kInvalidIndex = std::numeric_limits<uint32_t>::max();

// Doubles beyond float's range become infinities (which the mesh cleaning skips), not UB.
float to_float(double v) {
  constexpr double kMax = std::numeric_limits<float>::max();
  return v > kMax ? HUGE_VALF : v < -kMax ? -HUGE_VALF : static_cast<float>(v);
}

uint32_t to_index(double v) {
  return v >= 0 && v < double(kInvalidIndex) && v == std::floor(v) ? uint32_t(v) : kInvalidIndex;
}

void read_vertices(DataReader& in, const Element& e, TriangleMesh& mesh) {
  const auto has = [&](Role r) {
    return std::any_of(e.properties.begin(), e.properties.end(), [&](const Property& p) { return p.role == r; });
  };
  mesh.positions.assign(e.count, Vec3());
  if (has(Role::kNx)) mesh.normals.assign(e.count, Vec3());
  if (has(Role::kU)) mesh.uvs.assign(e.count, Vec2());
  for (uint64_t i = 0; i < e.count; ++i) {
    in.set_item(&e, i);
    for (const Property& p : e.properties) {
      if (p.list) {
        in.skip(p.type, in.read_count(p));
        continue;
      }
      const float v = to_float(in.read(p.type));
      switch (p.role) {
        case Role::kX: mesh.positions[i].x = v; break;
        case Role::kY: mesh.positions[i].y = v; break;
        case Role::kZ: mesh.positions[i].z = v; break;
        case Role::kNx: mesh.normals[i].x = v; break;
        case Role::kNy: mesh.normals[i].y = v; break;
        case Role::kNz: mesh.normals[i].z = v; break;
        case Role::kU: mesh.uvs[i].x = v; break;
        case Role::kV: mesh.uvs[i].y = v; break;
        default: break;
      }
    }
  }
}

// Faces (polygons, split into fans) or triangle strips (-1 restarts a strip). `corner_uvs` gets
// two floats per triangle corner of the polygons whose `texcoord` list has two values per vertex;
// they are usable when that is every triangle.
void read_faces(DataReader& in, const Element& e, std::vector<uint32_t>& indices, std::vector<float>& corner_uvs,
                uint64_t& short_faces) {
  const bool strips = e.name == "tristrips";
  std::vector<uint32_t> polygon;
  std::vector<float> texcoords;
  for (uint64_t i = 0; i < e.count; ++i) {
    in.set_item(&e, i);
    polygon.clear();
    texcoords.clear();
    bool has_texcoords = false;
    for (const Property& p : e.properties) {
      if (!p.list) {
        in.read(p.type);
        continue;
      }
      const uint64_t n = in.read_count(p);
      if (p.role == Role::kIndices) {
        polygon.reserve(n);  // read_count checked that the file holds n values
        for (uint64_t k = 0; k < n; ++k) {
          const double v = in.read(p.type);
          polygon.push_back(strips && v == -1 ? kInvalidIndex - 1 : to_index(v));  // strip restart marker
        }
      } else if (p.role == Role::kTexcoords) {
        has_texcoords = true;
        texcoords.reserve(n);
        for (uint64_t k = 0; k < n; ++k) texcoords.push_back(to_float(in.read(p.type)));
      } else {
        in.skip(p.type, n);
      }
    }
    if (strips) {
      size_t run = 0;  // vertices since the last restart
      for (size_t k = 0; k < polygon.size(); ++k) {
        if (polygon[k] == kInvalidIndex - 1) {
          run = 0;
          continue;
        }
        if (++run < 3) continue;
        const uint32_t a = polygon[k - 2], b = polygon[k - 1], c = polygon[k];
        if (a == b || b == c || a == c) continue;  // the strip's own joins, not faces
        const bool odd = (run - 3) % 2 == 1;
        indices.insert(indices.end(), {odd ? b : a, odd ? a : b, c});
      }
      continue;
    }
    if (polygon.size() < 3) {
      ++short_faces;
      continue;
    }
    const bool uvs = has_texcoords && texcoords.size() == 2 * polygon.size();
    for (size_t k = 1; k + 1 < polygon.size(); ++k) {
      indices.insert(indices.end(), {polygon[0], polygon[k], polygon[k + 1]});
      if (uvs)
        for (size_t c : {size_t(0), k, k + 1}) corner_uvs.insert(corner_uvs.end(), {texcoords[2 * c], texcoords[2 * c + 1]});
    }
  }
}

// Gives every triangle corner its own vertex, so per-face texture coordinates become vertex ones.
void split_corners(TriangleMesh& mesh, const std::vector<float>& corner_uvs) {
  TriangleMesh out;
  const size_t n = mesh.indices.size();
  out.positions.reserve(n);
  if (!mesh.normals.empty()) out.normals.reserve(n);
  out.uvs.reserve(n);
  out.indices.resize(n);
  for (size_t k = 0; k < n; ++k) {
    const uint32_t v = mesh.indices[k];
    if (v >= mesh.positions.size()) {
      out.indices[k] = kInvalidIndex;  // left for clean_mesh to skip
      continue;
    }
    out.indices[k] = static_cast<uint32_t>(out.positions.size());
    out.positions.push_back(mesh.positions[v]);
    if (!mesh.normals.empty()) out.normals.push_back(mesh.normals[v]);
    out.uvs.push_back({corner_uvs[2 * k], corner_uvs[2 * k + 1]});
  }
  mesh = std::move(out);
}

}  // namespace

PlyMesh parse_ply(std::string_view bytes, const std::string& name, Warnings& warnings) {
  const Header h = parse_header(bytes, name);
  check_declared_sizes(h, bytes.size() - h.data_offset, name);
  DataReader in(bytes, h, name);
  PlyMesh out;
  out.texture_file = h.texture_file;
  bool have_vertices = false;
  std::vector<float> corner_uvs;
  uint64_t short_faces = 0;
  std::string ignored;
  for (const Element& e : h.elements) {
    if (e.name == "vertex") {
      read_vertices(in, e, out.mesh);
      have_vertices = true;
    } else if (e.name == "face" || e.name == "tristrips") {
      read_faces(in, e, out.mesh.indices, corner_uvs, short_faces);
    } else {
      for (uint64_t i = 0; i < e.count; ++i) {
        in.set_item(&e, i);
        for (const Property& p : e.properties) p.list ? in.skip(p.type, in.read_count(p)) : in.skip(p.type, 1);
      }
      if (e.count > 0 && ignored.empty()) ignored = name + " element '" + printable(e.name) + "'";
    }
  }
  if (!have_vertices) throw InputError(name, "", "no 'vertex' element in the header");
  if (short_faces > 0) warnings.add("PLY faces with fewer than 3 vertices skipped", name, short_faces);
  if (!ignored.empty()) warnings.add("PLY elements other than vertex, face and tristrips ignored", ignored);
  if (!corner_uvs.empty() && corner_uvs.size() == 2 * out.mesh.indices.size()) {
    split_corners(out.mesh, corner_uvs);
  } else if (!corner_uvs.empty()) {
    warnings.add("PLY files whose face texcoord lists do not match their faces (texture coordinates dropped)", name);
  }
  return out;
}

}  // namespace obscura
