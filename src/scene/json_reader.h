// Strict reading of JSON documents by key path (scene files): values checked for type, range and
// length, each error an InputError naming the file and the JSON pointer of the key
// ("key /objects/3/quad/edge_u/1"). The scene reader and the animation reader share these.
#pragma once

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/json_keys.h"
#include "core/rgb.h"
#include "core/vec.h"

namespace obscura::json_reading {

using nlohmann::json;

// JSON pointer tokens (RFC 6901): "~" and "/" escaped.
inline std::string escape_pointer_token(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

inline std::string child(const std::string& path, const std::string& key) { return path + "/" + escape_pointer_token(key); }
inline std::string child(const std::string& path, size_t index) { return path + "/" + std::to_string(index); }

// "unknown material 'x' (did you mean 'y'?); known materials: ..." (`what` pluralised with an s).
inline std::string unknown_name(const std::string& what, const std::string& name, const std::vector<std::string>& known) {
  std::string list, best;
  size_t best_distance = 3;
  for (const std::string& n : known) {
    list += (list.empty() ? "" : ", ") + n;
    if (const size_t d = edit_distance(name, n); d < best_distance) best_distance = d, best = n;
  }
  return "unknown " + what + " '" + name + "'" + (best.empty() ? "" : " (did you mean '" + best + "'?)") +
         (list.empty() ? "; no " + what + "s are defined" : "; known " + what + "s: " + list);
}

class JsonReader {
 protected:
  explicit JsonReader(const std::string& file) : file_(file) {}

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

  const std::string& file_;
};

}  // namespace obscura::json_reading
