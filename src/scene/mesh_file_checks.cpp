#include "scene/mesh_file_checks.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "core/error.h"
#include "scene/percent_decoded.h"

namespace obscura {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Deeper than any real glTF or FBX file (they nest about 10 deep), far shallower than what
// overflows assimp's recursive parsers (about 10^5).
constexpr size_t kMaxNesting = 64;
// zlib's deflate expands at most 1032-fold, so an array cannot hold more than this many bytes
// per compressed byte.
constexpr uint64_t kMaxDeflateRatio = 1032;

uint64_t mul(uint64_t a, uint64_t b) {
  return b != 0 && a > std::numeric_limits<uint64_t>::max() / b ? std::numeric_limits<uint64_t>::max() : a * b;
}
uint64_t add(uint64_t a, uint64_t b) {
  return a > std::numeric_limits<uint64_t>::max() - b ? std::numeric_limits<uint64_t>::max() : a + b;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open file");
  std::string bytes(std::istreambuf_iterator<char>(in), {});
  if (in.bad()) throw InputError(path, "", "cannot read file");
  return bytes;
}

// ---- glTF 2.0

// Deepest nesting of [ and { outside strings.
size_t json_nesting(std::string_view s) {
  size_t depth = 0, deepest = 0;
  bool in_string = false;
  for (size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

class GltfChecker {
 public:
  GltfChecker(const json& doc, std::optional<uint64_t> glb_bin, const std::string& dir, const std::string& file)
      : doc_(doc), glb_bin_(glb_bin), dir_(dir), file_(file) {}

  void run() {
    if (!doc_.is_object()) fail("", "the glTF JSON is not an object");
    const json* asset = member(doc_, "asset");
    const json* version = asset && asset->is_object() ? member(*asset, "version") : nullptr;
    if (!version || !version->is_string()) fail("key /asset/version", "missing: not a glTF 2.0 file");
    const std::string v = version->get<std::string>();
    if (v.rfind("2.", 0) != 0) fail("key /asset/version", "glTF version '" + v.substr(0, 20) + "' is not supported (glTF 2.0)");
    buffers_ = &array("buffers");
    views_ = &array("bufferViews");
    accessors_ = &array("accessors");
    check_buffers();
    check_buffer_views();
    check_accessors();
  }

 private:
  [[noreturn]] void fail(const std::string& where, const std::string& message) const {
    throw InputError(file_, where, message);
  }

  static const json* member(const json& object, const char* key) {
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
  }

  // The array `key` of the document, each entry an object; empty when absent.
  const json& array(const char* key) const {
    static const json empty = json::array();
    const json* a = member(doc_, key);
    if (!a) return empty;
    if (!a->is_array()) fail(std::string("key /") + key, "expected an array");
    for (size_t i = 0; i < a->size(); ++i)
      if (!(*a)[i].is_object()) fail(std::string("key /") + key + "/" + std::to_string(i), "expected an object");
    return *a;
  }

  // A non-negative integer member, or `fallback` when absent (nullopt: required).
  uint64_t count(const json& object, const std::string& path, const char* key, std::optional<uint64_t> fallback) const {
    const json* v = member(object, key);
    if (!v) {
      if (!fallback) fail("key " + path + "/" + key, "missing");
      return *fallback;
    }
    if (v->is_number_unsigned()) return v->get<uint64_t>();
    if (v->is_number_integer() && v->get<int64_t>() >= 0) return uint64_t(v->get<int64_t>());
    fail("key " + path + "/" + key, "must be a non-negative integer");
  }

  // An index into `of`, the document's array `of_name`.
  size_t index(const json& object, const std::string& path, const char* key, const json& of, const char* of_name) const {
    const uint64_t i = count(object, path, key, std::nullopt);
    if (i >= of.size())
      fail("key " + path + "/" + key, "refers to " + std::string(of_name) + "[" + std::to_string(i) + "], which does not exist");
    return size_t(i);
  }

  // Bytes a buffer's data can hold: the GLB's BIN chunk, a data URI's decoded length (at most), an
  // external file's size; nullopt when the external file is missing (assimp reports that).
  std::optional<uint64_t> available(const json& buffer, size_t i) const {
    const json* uri = member(buffer, "uri");
    if (!uri) return i == 0 && glb_bin_ ? *glb_bin_ : 0;
    if (!uri->is_string()) fail("key /buffers/" + std::to_string(i) + "/uri", "expected a string");
    const std::string& u = uri->get_ref<const std::string&>();
    if (u.rfind("data:", 0) == 0) {
      const size_t comma = u.find(',');
      if (comma == std::string::npos) return 0;
      const uint64_t n = u.size() - comma - 1;
      const bool base64 = comma >= 7 && u.compare(comma - 7, 7, ";base64") == 0;
      return base64 ? (n * 3 + 3) / 4 : n;
    }
    std::error_code ec;
    const fs::path path = fs::path(dir_) / percent_decoded(u);
    if (!fs::is_regular_file(path, ec)) return std::nullopt;
    const uint64_t size = fs::file_size(path, ec);
    return ec ? std::nullopt : std::optional<uint64_t>(size);
  }

  void check_buffers() {
    const json& buffers = *buffers_;
    for (size_t i = 0; i < buffers.size(); ++i) {
      const std::string path = "/buffers/" + std::to_string(i);
      const uint64_t declared = count(buffers[i], path, "byteLength", std::nullopt);
      const std::optional<uint64_t> holds = available(buffers[i], i);
      if (holds && declared > *holds)
        fail("key " + path + "/byteLength", "declares " + std::to_string(declared) + " bytes but its data holds " +
                                                 (member(buffers[i], "uri") ? "at most " : "") + std::to_string(*holds));
      buffer_lengths_.push_back(declared);
    }
  }

  void check_buffer_views() {
    const json& views = *views_;
    for (size_t i = 0; i < views.size(); ++i) {
      const std::string path = "/bufferViews/" + std::to_string(i);
      const size_t buffer = index(views[i], path, "buffer", *buffers_, "buffers");
      const uint64_t offset = count(views[i], path, "byteOffset", 0), length = count(views[i], path, "byteLength", std::nullopt);
      if (add(offset, length) > buffer_lengths_[buffer])
        fail("key " + path, "bytes " + std::to_string(offset) + " to " + std::to_string(add(offset, length)) +
                                " lie outside buffers[" + std::to_string(buffer) + "] (" +
                                std::to_string(buffer_lengths_[buffer]) + " bytes)");
      const uint64_t stride = count(views[i], path, "byteStride", 0);
      if (member(views[i], "byteStride") && (stride < 4 || stride > 252))
        fail("key " + path + "/byteStride", "must be between 4 and 252");
      view_lengths_.push_back(length);
      view_strides_.push_back(stride);
    }
  }

  static uint64_t component_size(uint64_t type) {
    switch (type) {
      case 5120: case 5121: return 1;
      case 5122: case 5123: return 2;
      case 5125: case 5126: return 4;
      default: return 0;
    }
  }

  static uint64_t components(const std::string& type) {
    static const std::pair<const char*, uint64_t> kTypes[] = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4},
                                                              {"MAT2", 4},   {"MAT3", 9}, {"MAT4", 16}};
    for (const auto& [name, n] : kTypes)
      if (type == name) return n;
    return 0;
  }

  // `count` elements of `size` bytes at `offset` in bufferViews[view], `stride` apart (0: packed).
  void check_range(const std::string& path, size_t view, uint64_t offset, uint64_t n, uint64_t size, uint64_t stride,
                   const std::string& what) const {
    const uint64_t step = stride > 0 ? stride : size;
    const uint64_t end = add(offset, add(mul(n - 1, step), size));
    if (end > view_lengths_[view])
      fail("key " + path, "declares " + std::to_string(n) + " " + what + " (at least " + std::to_string(end) +
                              " bytes) but bufferViews[" + std::to_string(view) + "] holds " +
                              std::to_string(view_lengths_[view]));
  }

  void check_accessors() {
    const json& accessors = *accessors_;
    for (size_t i = 0; i < accessors.size(); ++i) {
      const json& a = accessors[i];
      const std::string path = "/accessors/" + std::to_string(i);
      const uint64_t type_code = count(a, path, "componentType", std::nullopt);
      const uint64_t size = component_size(type_code);
      if (size == 0) fail("key " + path + "/componentType", "unknown component type " + std::to_string(type_code));
      const json* type = member(a, "type");
      const uint64_t n_components = type && type->is_string() ? components(type->get<std::string>()) : 0;
      if (n_components == 0) fail("key " + path + "/type", "must be SCALAR, VEC2, VEC3, VEC4, MAT2, MAT3 or MAT4");
      const uint64_t n = count(a, path, "count", std::nullopt);
      if (n == 0) fail("key " + path + "/count", "must be at least 1");
      const uint64_t element = size * n_components;
      const std::string what = std::to_string(n_components) + "-component values of " + std::to_string(size) + " bytes";
      if (member(a, "bufferView")) {
        const size_t view = index(a, path, "bufferView", *views_, "bufferViews");
        check_range(path, view, count(a, path, "byteOffset", 0), n, element, view_strides_[view], what);
      }
      const json* sparse = member(a, "sparse");
      if (!sparse) continue;
      if (!sparse->is_object()) fail("key " + path + "/sparse", "expected an object");
      const std::string sp = path + "/sparse";
      const uint64_t patched = count(*sparse, sp, "count", std::nullopt);
      if (patched == 0 || patched > n)
        fail("key " + sp + "/count", "must be between 1 and the accessor's count (" + std::to_string(n) + ")");
      const json* indices = member(*sparse, "indices");
      const json* values = member(*sparse, "values");
      if (!indices || !indices->is_object()) fail("key " + sp + "/indices", "missing");
      if (!values || !values->is_object()) fail("key " + sp + "/values", "missing");
      const uint64_t index_size = component_size(count(*indices, sp + "/indices", "componentType", std::nullopt));
      if (index_size == 0) fail("key " + sp + "/indices/componentType", "unknown component type");
      check_range(sp + "/indices", index(*indices, sp + "/indices", "bufferView", *views_, "bufferViews"),
                  count(*indices, sp + "/indices", "byteOffset", 0), patched, index_size, 0, "sparse indices");
      check_range(sp + "/values", index(*values, sp + "/values", "bufferView", *views_, "bufferViews"),
                  count(*values, sp + "/values", "byteOffset", 0), patched, element, 0, "sparse " + what);
    }
  }

  const json& doc_;
  std::optional<uint64_t> glb_bin_;
  std::string dir_, file_;
  const json *buffers_ = nullptr, *views_ = nullptr, *accessors_ = nullptr;
  std::vector<uint64_t> buffer_lengths_, view_lengths_, view_strides_;
};

void check_gltf_json(std::string_view text, std::optional<uint64_t> glb_bin, const std::string& dir,
                     const std::string& file) {
  if (json_nesting(text) > kMaxNesting)
    throw InputError(file, "", "JSON nested more than " + std::to_string(kMaxNesting) + " levels deep");
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    const std::string message = e.what();
    const size_t at = message.find("] ");
    throw InputError(file, "", "not valid JSON: " + (at == std::string::npos ? message : message.substr(at + 2)));
  }
  GltfChecker(doc, glb_bin, dir, file).run();
}

uint32_t u32_le(std::string_view b, size_t at) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = v << 8 | static_cast<unsigned char>(b[at + i]);
  return v;
}
uint64_t u64_le(std::string_view b, size_t at) { return uint64_t(u32_le(b, at + 4)) << 32 | u32_le(b, at); }

// ---- FBX

constexpr std::string_view kFbxMagic("Kaydara FBX Binary  \0", 21);

class FbxBinaryChecker {
 public:
  FbxBinaryChecker(std::string_view bytes, const std::string& file) : b_(bytes), file_(file) {
    if (b_.size() < 27) fail(0, "too short for a binary FBX header");
    wide_ = u32_le(b_, 23) >= 7500;  // 64-bit node record fields from FBX 7.5 on
  }

  void run() {
    uint64_t pos = 27;
    nodes(pos, b_.size(), 0);
  }

 private:
  [[noreturn]] void fail(uint64_t at, const std::string& message) const {
    throw InputError(file_, "byte " + std::to_string(at), message);
  }

  uint64_t field(uint64_t at) const { return wide_ ? u64_le(b_, at) : u32_le(b_, at); }

  // Node records from `pos` to a null record or `end` (a parent's end, or the file's).
  void nodes(uint64_t& pos, uint64_t end, size_t depth) {
    const uint64_t header = wide_ ? 25 : 13;
    while (pos < end) {
      if (end - pos < header) {
        if (depth == 0) return;  // the top-level list may end at a footer; assimp reads no further
        fail(pos, "node record cut off");
      }
      const uint64_t node_end = field(pos), n_properties = field(pos + (wide_ ? 8 : 4)),
                     property_bytes = field(pos + (wide_ ? 16 : 8));
      const uint64_t name_length = static_cast<unsigned char>(b_[pos + header - 1]);
      if (node_end == 0 && n_properties == 0 && property_bytes == 0 && name_length == 0) {
        pos += header;  // null record: the end of this list
        return;
      }
      if (node_end <= pos || node_end > end)
        fail(pos, "node record ends at byte " + std::to_string(node_end) + ", outside its parent (bytes " +
                      std::to_string(pos) + " to " + std::to_string(end) + ")");
      uint64_t at = pos + header;
      if (name_length > node_end - at) fail(pos, "node name longer than the node");
      at += name_length;
      if (property_bytes > node_end - at) fail(pos, "property list longer than the node");
      if (n_properties > property_bytes) fail(pos, "more properties than the property list holds");
      properties(at, at + property_bytes, n_properties);
      at += property_bytes;
      if (at < node_end) {
        if (depth + 1 > kMaxNesting) fail(pos, "nodes nested more than " + std::to_string(kMaxNesting) + " levels deep");
        nodes(at, node_end, depth + 1);
      }
      pos = node_end;
    }
  }

  void properties(uint64_t at, uint64_t end, uint64_t n) const {
    for (uint64_t k = 0; k < n; ++k) {
      if (at >= end) fail(at, "property list cut off");
      const char type = b_[at++];
      const uint64_t left = end - at;
      uint64_t size = 0;
      switch (type) {
        case 'C': size = 1; break;
        case 'Y': size = 2; break;
        case 'I': case 'F': size = 4; break;
        case 'D': case 'L': size = 8; break;
        case 'S': case 'R':
          if (left < 4) fail(at, "property cut off");
          size = add(4, u32_le(b_, at));
          break;
        case 'f': case 'i': case 'd': case 'l': case 'b': {
          if (left < 12) fail(at, "array property cut off");
          const uint64_t n_values = u32_le(b_, at), encoding = u32_le(b_, at + 4), stored = u32_le(b_, at + 8);
          const uint64_t raw = mul(n_values, type == 'b' ? 1 : type == 'f' || type == 'i' ? 4 : 8);
          if (stored > left - 12) fail(at, "array data runs past its property list");
          if (encoding == 0 && raw != stored)
            fail(at, "array declares " + std::to_string(n_values) + " values (" + std::to_string(raw) +
                         " bytes) but stores " + std::to_string(stored));
          if (encoding == 1 && raw > mul(stored, kMaxDeflateRatio))
            fail(at, "array declares " + std::to_string(n_values) + " values (" + std::to_string(raw) +
                         " bytes), more than its " + std::to_string(stored) + " compressed bytes can hold");
          if (encoding > 1) fail(at, "unknown array encoding " + std::to_string(encoding));
          size = 12 + stored;
          break;
        }
        default: fail(at - 1, "unknown property type");
      }
      if (size > left) fail(at, "property runs past its property list");
      at += size;
    }
  }

  std::string_view b_;
  const std::string& file_;
  bool wide_ = false;
};

// ASCII FBX: braces nest no deeper than kMaxNesting, and every array's declared count `*N` fits
// in the bytes that follow (each value takes a digit and a comma).
void check_fbx_ascii(std::string_view s, const std::string& file) {
  size_t depth = 0, line = 1;
  bool in_string = false;
  for (size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '\n') ++line;
    if (in_string) {
      if (c == '"' || c == '\n') in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == ';') {
      while (i + 1 < s.size() && s[i + 1] != '\n') ++i;
    } else if (c == '{') {
      if (++depth > kMaxNesting)
        throw InputError(file, "line " + std::to_string(line), "nested more than " + std::to_string(kMaxNesting) + " levels deep");
    } else if (c == '}') {
      if (depth > 0) --depth;
    } else if (c == '*' && i + 1 < s.size() && std::isdigit(static_cast<unsigned char>(s[i + 1]))) {
      uint64_t n = 0;
      size_t j = i + 1;
      for (; j < s.size() && std::isdigit(static_cast<unsigned char>(s[j])); ++j) n = add(mul(n, 10), uint64_t(s[j] - '0'));
      if (n > (s.size() - j) / 2 + 1)
        throw InputError(file, "line " + std::to_string(line),
                         "array declares " + std::to_string(n) + " values but only " + std::to_string(s.size() - j) +
                             " bytes follow");
      i = j - 1;
    }
  }
}

// ---- OBJ: its material libraries

// Lines of `s` (without their "\n" or "\r\n"), with 1-based numbers.
template <typename Visit>
void for_each_line(std::string_view s, Visit visit) {
  size_t line = 0;
  for (size_t pos = 0; pos < s.size();) {
    const size_t end = std::min(s.find('\n', pos), s.size());
    std::string_view text = s.substr(pos, end - pos);
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    visit(++line, text);
    pos = end + 1;
  }
}

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// The first word of a line and the rest after it.
std::pair<std::string_view, std::string_view> keyword(std::string_view line) {
  line = trimmed(line);
  const size_t end = std::min(line.find_first_of(" \t"), line.size());
  return {line.substr(0, end), trimmed(line.substr(end))};
}

// Assimp 5.2's MTL reader applies a texture statement (map_Kd x) to the current material, and
// before the first `newmtl` there is none: it dereferences null (found by the mesh_import
// fuzzer). No real library has statements before its first material, so they are refused.
void check_mtl(std::string_view s, const std::string& file) {
  bool in_material = false;
  for_each_line(s, [&](size_t line, std::string_view text) {
    const auto [word, rest] = keyword(text);
    if (word.empty() || word[0] == '#' || in_material) return;
    if (word == "newmtl") {
      in_material = true;
      return;
    }
    throw InputError(file, "line " + std::to_string(line),
                     "'" + std::string(word.substr(0, 20)) + "' before the first 'newmtl' (no material to apply it to)");
  });
}

}  // namespace

void check_obj(std::string_view bytes, const std::string& dir) {
  for_each_line(bytes, [&](size_t, std::string_view text) {
    if (keyword(text).first != "mtllib") return;
    // Assimp takes the rest of the line, up to a NUL or form feed, as one name, trailing blanks
    // included; the name without them is checked too.
    std::string_view rest = text.substr(text.find("mtllib") + 6);
    while (!rest.empty() && (rest.front() == ' ' || rest.front() == '\t')) rest.remove_prefix(1);
    rest = rest.substr(0, std::min(rest.find_first_of(std::string_view("\0\f", 2)), rest.size()));
    for (const std::string_view name : {rest, trimmed(rest)}) {
      if (name.empty()) continue;
      const fs::path mtl = fs::path(dir) / std::string(name);
      std::error_code ec;
      if (fs::is_regular_file(mtl, ec)) check_mtl(read_file(mtl.string()), mtl.string());
    }
  });
}

bool is_mesh_extension(const std::string& extension) {
  for (const char* e : {".obj", ".ply", ".gltf", ".glb", ".fbx"})
    if (extension == e) return true;
  return false;
}

std::string mesh_extension_list() { return ".obj, .ply, .gltf, .glb, .fbx"; }

void check_gltf(std::string_view json_text, const std::string& dir, const std::string& file) {
  check_gltf_json(json_text, std::nullopt, dir, file);
}

void check_glb(std::string_view b, const std::string& file) {
  if (b.size() < 12) throw InputError(file, "", "too short for a GLB header (12 bytes)");
  if (b.substr(0, 4) != "glTF") throw InputError(file, "", "not a binary glTF file (no 'glTF' signature)");
  const uint32_t version = u32_le(b, 4), length = u32_le(b, 8);
  if (version != 2) throw InputError(file, "", "GLB version " + std::to_string(version) + " is not supported (glTF 2.0)");
  if (length > b.size())
    throw InputError(file, "", "the header declares " + std::to_string(length) + " bytes but the file has " +
                                   std::to_string(b.size()));
  if (length < 20) throw InputError(file, "", "no JSON chunk");
  const uint32_t json_length = u32_le(b, 12);
  if (b.substr(16, 4) != "JSON") throw InputError(file, "byte 16", "the first chunk is not JSON");
  if (json_length > length - 20)
    throw InputError(file, "byte 12", "the JSON chunk declares " + std::to_string(json_length) + " bytes but " +
                                          std::to_string(length - 20) + " follow");
  std::optional<uint64_t> bin;
  const uint64_t next = 20 + uint64_t(json_length);
  if (next + 8 <= length && b.substr(next + 4, 4) == std::string_view("BIN\0", 4)) {
    bin = u32_le(b, next);
    if (*bin > length - next - 8)
      throw InputError(file, "byte " + std::to_string(next), "the BIN chunk declares " + std::to_string(*bin) +
                                                                 " bytes but " + std::to_string(length - next - 8) + " follow");
  }
  check_gltf_json(b.substr(20, json_length), bin, fs::path(file).parent_path().string(), file);
}

void check_fbx(std::string_view bytes, const std::string& file) {
  if (bytes.substr(0, kFbxMagic.size()) == kFbxMagic) FbxBinaryChecker(bytes, file).run();
  else check_fbx_ascii(bytes, file);
}

void check_mesh_file(const std::string& path, const std::string& extension) {
  if (!is_mesh_extension(extension))
    throw InputError(path, "", "not a mesh format obscura reads (" + mesh_extension_list() + ", or a .json scene)");
  if (extension == ".obj") check_obj(read_file(path), fs::path(path).parent_path().string());
  else if (extension == ".gltf") check_gltf(read_file(path), fs::path(path).parent_path().string(), path);
  else if (extension == ".glb") check_glb(read_file(path), path);
  else if (extension == ".fbx") check_fbx(read_file(path), path);
}

}  // namespace obscura
