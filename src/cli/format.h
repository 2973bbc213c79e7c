// Small text helpers shared by the commands: counts for summary lines, name lists, extensions.
#pragma once

#include <cstdint>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "core/file_extension.h"

namespace obscura::cli {

// 1234567 -> "1.23M", 12345 -> "12.3k".
inline std::string format_count(uint64_t n) {
  char buf[32];
  if (n >= 1000000) std::snprintf(buf, sizeof buf, "%.2fM", n / 1e6);
  else if (n >= 1000) std::snprintf(buf, sizeof buf, "%.1fk", n / 1e3);
  else std::snprintf(buf, sizeof buf, "%llu", static_cast<unsigned long long>(n));
  return buf;
}

// 0.01 -> "0.01", 16 -> "16": a default value for a help text.
inline std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// {"a", "b", "c"} -> "a, b, c" (or "a|b|c" with separator "|"): registry names for help texts.
inline std::string join(const std::vector<std::string>& names, const std::string& separator = ", ") {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : separator) + n;
  return out;
}

}  // namespace obscura::cli
