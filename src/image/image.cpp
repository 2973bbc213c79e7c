#include "image/image.h"

#include "core/error.h"

namespace obscura {

Image::Image(int width_, int height_) : width(width_), height(height_) {
  if (width < 0 || height < 0)
    throw InputError("", "", "invalid image size " + std::to_string(width) + "x" + std::to_string(height));
}

ImageLayer& Image::add_layer(const std::string& name) {
  if (name.empty()) throw InputError("", "", "image layer name is empty");
  if (find(name)) throw InputError("", "", "duplicate image layer '" + name + "'");
  layers.push_back({name, std::vector<Rgb>(pixel_count())});
  return layers.back();
}

const ImageLayer* Image::find(const std::string& name) const {
  for (const ImageLayer& layer : layers)
    if (layer.name == name) return &layer;
  return nullptr;
}

ImageLayer* Image::find(const std::string& name) {
  return const_cast<ImageLayer*>(static_cast<const Image*>(this)->find(name));
}

}  // namespace obscura
