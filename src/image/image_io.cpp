#include "image/image_io.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/file_extension.h"

namespace obscura {

namespace {

constexpr char unknown_format[] = "unknown image format (use .png or .exr)";

}  // namespace

void write_image(const std::string& path, const Image& image, const ToneMap& tone) {
  const std::string ext = lower_extension(path);
  if (ext == ".png") {
    if (image.layers.empty()) throw InputError(path, "", "image has no layers");
    write_png(path, image, image.layers.front().name, tone);
  } else if (ext == ".exr") {
    write_exr(path, image);
  } else {
    throw InputError(path, "", unknown_format);
  }
}

Image read_image(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open image");
  std::array<unsigned char, 8> magic{};
  in.read(reinterpret_cast<char*>(magic.data()), magic.size());
  const auto got = static_cast<size_t>(in.gcount());
  const auto starts_with = [&](std::initializer_list<unsigned char> sig) {
    return got >= sig.size() && std::equal(sig.begin(), sig.end(), magic.begin());
  };
  if (starts_with({0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'})) return read_png(path);
  if (starts_with({0x76, 0x2f, 0x31, 0x01})) return read_exr(path);
  // A known extension with the wrong contents is a damaged file rather than an unsupported one.
  const std::string ext = lower_extension(path);
  if (ext == ".png" || ext == ".exr") throw InputError(path, "", "not a valid " + ext.substr(1) + " file");
  throw InputError(path, "", unknown_format);
}

}  // namespace obscura
