// Numeric options, registered so that every one refuses what is not a number of its kind before
// CLI11 converts it: a count (spp, rays, seed, threads) must be a whole number >= 0 that fits its
// type, so "-1" is not wrapped round to 2^64 - 1 and "5000000000" is not a confusing CLI11
// message; a real number must be finite, so "nan" and "inf" never reach the renderer. These are
// usage errors (exit 2); ranges (spp >= 1, dmax > 0) are checked by the settings' validate().
#pragma once

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace obscura::cli {

namespace detail {

template <class T>
struct ValueType {
  using type = T;
};
template <class T>
struct ValueType<std::optional<T>> {
  using type = T;
};
template <class T>
struct ValueType<std::vector<T>> {
  using type = T;
};

// A whole number: optional sign (a minus only where `allow_negative`), then decimal digits, and
// within [lo, hi].
inline std::string check_integer(const std::string& text, bool allow_negative, long double lo, long double hi) {
  size_t i = 0;
  if (i < text.size() && (text[i] == '+' || (allow_negative && text[i] == '-'))) ++i;
  const bool digits = i < text.size() && text.find_first_not_of("0123456789", i) == std::string::npos;
  if (!digits)
    return "'" + text + "' is not a whole number" + (allow_negative ? "" : " >= 0");
  const long double v = std::strtold(text.c_str(), nullptr);
  if (v < lo || v > hi) {
    char range[96];
    std::snprintf(range, sizeof range, "%.0Lf to %.0Lf", lo, hi);
    return "'" + text + "' is out of range (" + range + ")";
  }
  return "";
}

// A finite real number in the usual notations (1, -2.5, 1e-3); not nan, inf or empty.
inline std::string check_real(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) return "'" + text + "' is not a number";
  if (!std::isfinite(v)) return "'" + text + "' is not a finite number";
  if (std::abs(v) > std::numeric_limits<float>::max()) return "'" + text + "' is too large";
  return "";
}

template <class T>
CLI::Validator number_validator() {
  using V = typename ValueType<T>::type;
  static_assert(std::is_arithmetic_v<V>, "a numeric option");
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if constexpr (std::is_floating_point_v<V>) {
          return check_real(text);
        } else {
          return check_integer(text, std::is_signed_v<V>, static_cast<long double>(std::numeric_limits<V>::min()),
                               static_cast<long double>(std::numeric_limits<V>::max()));
        }
      },
      "", "");
}

}  // namespace detail

// A comma-separated list of finite numbers with one of the `counts` allowed ("r,g,b or one
// number": {1, 3}; a point: {3}).
inline CLI::Validator number_list(std::vector<size_t> counts, const std::string& expected) {
  return CLI::Validator(
      [counts, expected](std::string& text) -> std::string {
        size_t n = 0, start = 0;
        while (true) {
          const size_t comma = text.find(',', start);
          const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
          const std::string bad = detail::check_real(item);
          if (!bad.empty()) return "'" + text + "': " + bad + " (expected " + expected + ")";
          ++n;
          if (comma == std::string::npos) break;
          start = comma + 1;
        }
        for (size_t c : counts)
          if (c == n) return "";
        return "'" + text + "' has " + std::to_string(n) + " numbers (expected " + expected + ")";
      },
      "", "");
}

// add_option with the check that fits `value`'s type (uint32_t, uint64_t, int, float, double,
// std::optional of them, or std::vector of them for comma-separated lists).
template <class T>
CLI::Option* add_number(CLI::App& app, const std::string& name, T& value, const std::string& description) {
  return app.add_option(name, value, description)->check(detail::number_validator<T>());
}

}  // namespace obscura::cli
