#include "image/texture.h"

#include <stb/stb_image.h>  // implementation lives in libstb.so

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <fstream>
#include <iterator>
#include <memory>

#include "core/error.h"
#include "image/tone_map.h"

namespace obscura {

namespace {

// Wraps a texel coordinate (repeat) into [0, n).
int wrap(int i, int n) {
  const int m = i % n;
  return m < 0 ? m + n : m;
}

// Bilinear weights and the four texel indices around `uv`. Texel centres sit at half-integers;
// v = 0 is the bottom of the image while row 0 of the data is the top, hence the flip.
struct Footprint {
  size_t i00, i10, i01, i11;
  float fx, fy;
};

Footprint footprint(Vec2 uv, int width, int height) {
  // Reduce to [0, 1] first so huge coordinates cannot overflow the integer conversion.
  const float u = uv.x - std::floor(uv.x);
  const float v = uv.y - std::floor(uv.y);
  const float x = u * static_cast<float>(width) - 0.5f;
  const float y = (1.0f - v) * static_cast<float>(height) - 0.5f;
  const float x0f = std::floor(x), y0f = std::floor(y);
  const int x0 = wrap(static_cast<int>(x0f), width), x1 = wrap(static_cast<int>(x0f) + 1, width);
  const int y0 = wrap(static_cast<int>(y0f), height), y1 = wrap(static_cast<int>(y0f) + 1, height);
  const auto at = [width](int px, int py) {
    return static_cast<size_t>(py) * static_cast<size_t>(width) + static_cast<size_t>(px);
  };
  return {at(x0, y0), at(x1, y0), at(x0, y1), at(x1, y1), x - x0f, y - y0f};
}

template <typename T>
T blend(const std::vector<T>& data, const Footprint& f) {
  const T top = data[f.i00] * (1 - f.fx) + data[f.i10] * f.fx;
  const T bottom = data[f.i01] * (1 - f.fx) + data[f.i11] * f.fx;
  return top * (1 - f.fy) + bottom * f.fy;
}

bool valid_uv(Vec2 uv) { return std::isfinite(uv.x) && std::isfinite(uv.y); }

// 8-bit sRGB codes to linear, computed once (immutable after initialisation).
const std::array<float, 256>& srgb8_table() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) t[static_cast<size_t>(i)] = srgb_to_linear(static_cast<float>(i) / 255.0f);
    return t;
  }();
  return table;
}

struct StbFree {
  void operator()(void* p) const { stbi_image_free(p); }
};

// Colour channels are sRGB-encoded; alpha (channel 2 of grey+alpha, 4 of RGBA) is linear coverage.
template <typename T>
Texture to_texture(const T* data, int width, int height, int channels, float (*colour)(T), float (*coverage)(T)) {
  const size_t count = static_cast<size_t>(width) * static_cast<size_t>(height);
  const bool has_alpha = channels == 2 || channels == 4;
  const int colour_channels = has_alpha ? channels - 1 : channels;
  std::vector<Rgb> texels(count);
  std::vector<float> alpha(has_alpha ? count : 0);
  for (size_t i = 0; i < count; ++i) {
    const T* p = data + i * static_cast<size_t>(channels);
    texels[i] = colour_channels >= 3 ? Rgb(colour(p[0]), colour(p[1]), colour(p[2])) : Rgb(colour(p[0]));
    if (has_alpha) alpha[i] = coverage(p[channels - 1]);
  }
  return Texture(width, height, std::move(texels), std::move(alpha));
}

}  // namespace

Texture::Texture(int width, int height, std::vector<Rgb> texels, std::vector<float> alpha)
    : width_(width), height_(height), texels_(std::move(texels)), alpha_(std::move(alpha)) {
  const size_t count = static_cast<size_t>(std::max(width, 0)) * static_cast<size_t>(std::max(height, 0));
  if (width < 0 || height < 0 || texels_.size() != count || (!alpha_.empty() && alpha_.size() != count))
    throw InputError("", "",
                     "texture data does not match its size " + std::to_string(width) + "x" + std::to_string(height));
  // Accumulate in double: large textures would lose precision in float.
  double sum[3] = {0, 0, 0};
  for (const Rgb& t : texels_)
    for (int c = 0; c < 3; ++c) sum[c] += t[c];
  if (count > 0)
    average_ = Rgb(static_cast<float>(sum[0] / static_cast<double>(count)),
                   static_cast<float>(sum[1] / static_cast<double>(count)),
                   static_cast<float>(sum[2] / static_cast<double>(count)));
}

Rgb Texture::lookup(Vec2 uv) const {
  if (texels_.empty()) return Rgb(0);
  if (!valid_uv(uv)) return average_;
  return blend(texels_, footprint(uv, width_, height_));
}

float Texture::alpha(Vec2 uv) const {
  if (alpha_.empty()) return 1;
  if (!valid_uv(uv)) return 1;
  return blend(alpha_, footprint(uv, width_, height_));
}

Texture decode_texture(const std::vector<uint8_t>& bytes, const std::string& name) {
  if (bytes.empty()) throw InputError(name, "", "texture file is empty");
  if (bytes.size() > static_cast<size_t>(INT_MAX)) throw InputError(name, "", "texture file is too large");
  const auto* data = bytes.data();
  const int size = static_cast<int>(bytes.size());
  int width = 0, height = 0, channels = 0;
  const auto fail = [&] {
    return InputError(name, "", std::string("cannot decode texture: ") + stbi_failure_reason());
  };
  // stb_image allocates what the header declares and zero-fills missing data, so a 64-byte file
  // can ask for gigabytes. Refuse sizes no real texture has, and headers that promise far more
  // texels than the file could hold even at the best compression ratios seen in practice.
  if (!stbi_info_from_memory(data, size, &width, &height, &channels)) throw fail();
  constexpr uint64_t kMaxTexels = uint64_t{1} << 26;  // 8192 x 8192
  // Texels per file byte at the format's best compression: PNG's deflate tops out near 1032:1,
  // x 8 for 1-bit PNG; GIF's LZW codes stand for at most 4096 pixels in 12 bits. The others (JPEG,
  // BMP and TGA run lengths, Radiance HDR, PSD, PNM) stay below 1024: a progressive JPEG's
  // DC-only scan, the densest, takes at least a bit per 8x8 block (512 per byte). An
  // uncompressed BMP declaring 16515070 x 2 texels in 2 KB would otherwise be zero-filled.
  const bool png = bytes.size() >= 4 && bytes[0] == 0x89 && bytes[1] == 'P' && bytes[2] == 'N' && bytes[3] == 'G';
  const bool gif = bytes.size() >= 4 && bytes[0] == 'G' && bytes[1] == 'I' && bytes[2] == 'F' && bytes[3] == '8';
  const uint64_t kMaxTexelsPerByte = png ? 16384 : gif ? 4096 : 1024;
  const uint64_t texels = uint64_t(width) * uint64_t(height);
  if (texels > kMaxTexels)
    throw InputError(name, "", "texture is " + std::to_string(width) + "x" + std::to_string(height) +
                                   ", larger than the 8192x8192 limit");
  if (texels > kMaxTexelsPerByte * bytes.size() + (uint64_t{1} << 16))
    throw InputError(name, "", "texture header declares " + std::to_string(width) + "x" + std::to_string(height) +
                                   " texels, more than a " + std::to_string(bytes.size()) + "-byte file can hold");

  if (stbi_is_hdr_from_memory(data, size)) {  // Radiance .hdr is already linear
    std::unique_ptr<float, StbFree> pixels(stbi_loadf_from_memory(data, size, &width, &height, &channels, 0));
    if (!pixels) throw fail();
    const auto same = [](float f) { return f; };
    return to_texture<float>(pixels.get(), width, height, channels, same, same);
  }
  if (stbi_is_16_bit_from_memory(data, size)) {
    std::unique_ptr<stbi_us, StbFree> pixels(stbi_load_16_from_memory(data, size, &width, &height, &channels, 0));
    if (!pixels) throw fail();
    return to_texture<stbi_us>(
        pixels.get(), width, height, channels,
        [](stbi_us c) { return srgb_to_linear(static_cast<float>(c) / 65535.0f); },
        [](stbi_us c) { return static_cast<float>(c) / 65535.0f; });
  }
  std::unique_ptr<stbi_uc, StbFree> pixels(stbi_load_from_memory(data, size, &width, &height, &channels, 0));
  if (!pixels) throw fail();
  return to_texture<stbi_uc>(
      pixels.get(), width, height, channels, [](stbi_uc c) { return srgb8_table()[c]; },
      [](stbi_uc c) { return static_cast<float>(c) / 255.0f; });
}

Texture load_texture(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open texture");
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(path, "", "cannot read texture");
  return decode_texture(bytes, path);
}

}  // namespace obscura
