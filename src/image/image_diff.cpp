#include "image/image_diff.h"

#include <cmath>
#include <limits>

#include "core/error.h"

namespace obscura {

namespace {

LayerDiff diff_layer(const std::string& name, const ImageLayer& a, const ImageLayer& b) {
  LayerDiff d;
  d.layer = name;
  double squared = 0, relative = 0;
  for (size_t i = 0; i < a.pixels.size() && i < b.pixels.size(); ++i) {
    const Rgb& pa = a.pixels[i];
    const Rgb& pb = b.pixels[i];
    if (!pa.is_finite() || !pb.is_finite()) {
      ++d.nonfinite;
      continue;
    }
    double pixel_relative = 0;
    for (int c = 0; c < 3; ++c) {
      const double e = double(pa[c]) - double(pb[c]);
      squared += e * e;
      pixel_relative += std::fabs(e) / (std::fabs(double(pb[c])) + relative_error_epsilon);
    }
    relative += pixel_relative / 3;
    ++d.pixels;
  }
  if (d.pixels == 0) {
    d.mse = d.rmse = d.mean_relative_error = std::numeric_limits<double>::quiet_NaN();
    return d;
  }
  d.mse = squared / (3.0 * double(d.pixels));
  d.rmse = std::sqrt(d.mse);
  d.mean_relative_error = relative / double(d.pixels);
  return d;
}

}  // namespace

std::vector<LayerDiff> diff_images(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height)
    throw InputError("", "",
                     "image sizes differ: " + std::to_string(a.width) + "x" + std::to_string(a.height) + " vs " +
                         std::to_string(b.width) + "x" + std::to_string(b.height));
  std::vector<LayerDiff> result;
  if (a.layers.size() == 1 && b.layers.size() == 1) {
    result.push_back(diff_layer(a.layers.front().name, a.layers.front(), b.layers.front()));
    return result;
  }
  for (const ImageLayer& layer : a.layers)
    if (const ImageLayer* other = b.find(layer.name)) result.push_back(diff_layer(layer.name, layer, *other));
  return result;
}

}  // namespace obscura
