// Conversion between linear radiance and display-encoded 8-bit sRGB.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/rgb.h"

namespace obscura {

// How linear values are mapped to a display image. Plain settings; defaults leave values untouched.
struct ToneMap {
  float exposure = 0;  // in stops: values are multiplied by 2^exposure before encoding
  float scale() const { return std::exp2(exposure); }
};

// Exact sRGB transfer functions (IEC 61966-2-1 piecewise curve, not a 2.2 gamma).
// Non-finite inputs (NaN, +-Inf) map to 0 so a stray sample never turns a pixel white.
float srgb_to_linear(float encoded);
float linear_to_srgb(float linear);  // unclamped: values above 1 stay above 1
// Clamps to [0, 1], encodes, rounds to nearest: 0 -> 0, 0.5 -> 188, 1 -> 255.
uint8_t to_srgb8(float linear);

}  // namespace obscura
