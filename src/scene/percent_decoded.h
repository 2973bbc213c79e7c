// URIs inside mesh files (glTF buffers and images, texture references) may escape characters as
// %XX; both the pre-import checks and the texture loader must resolve them to the same file.
#pragma once

#include <string>
#include <string_view>

namespace obscura {

// `s` with every %XX (two hex digits) replaced by its byte; a lone or malformed % stays as it is.
std::string percent_decoded(std::string_view s);

}  // namespace obscura
