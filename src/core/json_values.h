// Colours and vectors as JSON arrays, the one spelling every settings writer and report uses, and
// the one strict reading of counts.
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <type_traits>

#include "core/rgb.h"
#include "core/vec.h"

namespace obscura {

inline nlohmann::json to_json_array(Rgb c) { return nlohmann::json::array({c.r, c.g, c.b}); }
inline nlohmann::json to_json_array(Vec3 v) { return nlohmann::json::array({v.x, v.y, v.z}); }

// `v` as an unsigned integer of type T when it is a whole number from 0 to T's maximum (5 and 5.0
// alike); nullopt for negatives, fractions, numbers beyond T and non-numbers. nlohmann's get<T>
// wraps -1 to T's maximum and casts 1e12 to uint32_t, which is undefined behaviour.
template <typename T>
std::optional<T> json_unsigned(const nlohmann::json& v) {
  static_assert(std::is_unsigned_v<T>);
  constexpr uint64_t kMax = std::numeric_limits<T>::max();
  if (v.is_number_unsigned()) return v.get<uint64_t>() <= kMax ? std::optional<T>(T(v.get<uint64_t>())) : std::nullopt;
  if (v.is_number_integer()) {
    const int64_t i = v.get<int64_t>();
    return i >= 0 && uint64_t(i) <= kMax ? std::optional<T>(T(i)) : std::nullopt;
  }
  if (v.is_number_float()) {
    const double d = v.get<double>();
    const double limit = std::ldexp(1.0, std::numeric_limits<T>::digits);  // 2^bits, exactly
    return d >= 0 && d < limit && d == std::floor(d) ? std::optional<T>(T(d)) : std::nullopt;
  }
  return std::nullopt;
}

}  // namespace obscura
