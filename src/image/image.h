// A multi-layer float image: the final colour plus any number of named AOVs (albedo, normal, ...).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/rgb.h"

namespace obscura {

struct ImageLayer {
  std::string name;
  std::vector<Rgb> pixels;  // width * height, row-major, row 0 = top of the image
};

// Layer order is meaningful: layers[0] is "the" image (the final colour), the one written to PNG.
// Every layer has width * height pixels; add layers through add_layer to keep that true.
class Image {
 public:
  Image() = default;
  Image(int width, int height);  // throws InputError for negative sizes

  int width = 0, height = 0;
  std::vector<ImageLayer> layers;

  size_t pixel_count() const { return static_cast<size_t>(width) * static_cast<size_t>(height); }
  // Appends a zero-filled layer. Throws InputError if a layer of that name exists or the name is
  // empty. The reference is invalidated by the next add_layer.
  ImageLayer& add_layer(const std::string& name);
  // nullptr when there is no such layer.
  const ImageLayer* find(const std::string& name) const;
  ImageLayer* find(const std::string& name);
  // Unchecked, like std::vector::operator[].
  Rgb& at(size_t layer_index, int x, int y) { return layers[layer_index].pixels[index(x, y)]; }
  const Rgb& at(size_t layer_index, int x, int y) const { return layers[layer_index].pixels[index(x, y)]; }

 private:
  size_t index(int x, int y) const {
    return static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x);
  }
};

}  // namespace obscura
