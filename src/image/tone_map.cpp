#include "image/tone_map.h"

#include <algorithm>

namespace obscura {

float srgb_to_linear(float encoded) {
  if (!std::isfinite(encoded)) return 0;
  if (encoded <= 0.04045f) return encoded / 12.92f;
  return std::pow((encoded + 0.055f) / 1.055f, 2.4f);
}

float linear_to_srgb(float linear) {
  if (!std::isfinite(linear)) return 0;
  if (linear <= 0.0031308f) return linear * 12.92f;
  return 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

uint8_t to_srgb8(float linear) {
  const float encoded = linear_to_srgb(std::clamp(std::isfinite(linear) ? linear : 0.0f, 0.0f, 1.0f));
  return static_cast<uint8_t>(std::clamp(encoded * 255.0f + 0.5f, 0.0f, 255.0f));
}

}  // namespace obscura
