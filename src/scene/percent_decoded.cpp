#include "scene/percent_decoded.h"

#include <cctype>

namespace obscura {

namespace {
int hex_digit(char c) {
  const unsigned char u = static_cast<unsigned char>(c);
  if (std::isdigit(u)) return c - '0';
  return std::tolower(u) - 'a' + 10;
}
}  // namespace

std::string percent_decoded(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out += static_cast<char>(hex_digit(s[i + 1]) * 16 + hex_digit(s[i + 2]));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

}  // namespace obscura
