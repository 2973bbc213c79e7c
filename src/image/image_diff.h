// Per-layer error metrics between two images (the CLI's `diff` command and regression tests).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "image/image.h"

namespace obscura {

struct LayerDiff {
  std::string layer;
  double mse = 0;   // mean over compared pixels and the 3 channels of (a - b)^2
  double rmse = 0;  // sqrt(mse)
  // Mean over compared pixels of the channel-averaged |a - b| / (|b| + relative_error_epsilon).
  double mean_relative_error = 0;
  size_t pixels = 0;     // pixels compared
  size_t nonfinite = 0;  // pixels skipped because a channel in a or b was NaN or infinite
};

// Keeps the relative error bounded where the reference b is black: a difference of 0.01 against
// black counts as 100% error, which is below what is visible in an 8-bit image.
constexpr double relative_error_epsilon = 0.01;

// Compares every layer present in both images, matched by name, in a's order; when both images
// have exactly one layer they are compared whatever their names (the result takes a's name).
// b is the reference. When no pixel could be compared the metrics are NaN.
// Throws InputError("image sizes differ: WxH vs WxH") on a size mismatch.
std::vector<LayerDiff> diff_images(const Image& a, const Image& b);

}  // namespace obscura
