// A decoded colour texture in linear RGB with optional alpha, sampled with bilinear filtering.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/rgb.h"
#include "core/vec.h"

namespace obscura {

class Texture {
 public:
  Texture() = default;
  Texture(int width, int height, std::vector<Rgb> texels, std::vector<float> alpha = {});
  int width() const { return width_; }
  int height() const { return height_; }
  bool has_alpha() const { return !alpha_.empty(); }
  // Bilinear lookup, wrapping (repeat) in both directions; v = 0 is the bottom row (OBJ/glTF
  // conventions differ: importers flip v as needed before calling).
  Rgb lookup(Vec2 uv) const;
  float alpha(Vec2 uv) const;
  // Mean texel colour, used where one reflectivity per surface is needed (Rave).
  Rgb average() const { return average_; }
  // The texels, row 0 at the top, and the alpha channel (empty without one): for exporters and
  // for fingerprints of a scene's content.
  const std::vector<Rgb>& texels() const { return texels_; }
  const std::vector<float>& alpha_values() const { return alpha_; }

 private:
  int width_ = 0, height_ = 0;
  std::vector<Rgb> texels_;  // row 0 = top of the image file
  std::vector<float> alpha_;
  Rgb average_;
};

// Decodes PNG, JPEG, BMP, TGA (8-bit colour textures are sRGB-encoded and converted to linear).
// Throws InputError naming `name` if the data cannot be decoded.
Texture decode_texture(const std::vector<uint8_t>& bytes, const std::string& name);
Texture load_texture(const std::string& path);

}  // namespace obscura
