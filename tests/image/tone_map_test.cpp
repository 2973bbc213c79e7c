#include "image/tone_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace obscura {
namespace {

TEST(ToneMap, KnownSrgbValues) {
  EXPECT_EQ(to_srgb8(0.0f), 0);
  EXPECT_EQ(to_srgb8(1.0f), 255);
  EXPECT_EQ(to_srgb8(0.5f), 188);
  EXPECT_EQ(to_srgb8(0.2158605f), 128);  // sRGB 128/255 decodes to 0.2158605
  EXPECT_EQ(to_srgb8(0.001f), 3);        // linear segment: 0.001 * 12.92 * 255 = 3.29
}

TEST(ToneMap, ClampsAndRejectsNonFinite) {
  EXPECT_EQ(to_srgb8(-1.0f), 0);
  EXPECT_EQ(to_srgb8(7.0f), 255);
  EXPECT_EQ(to_srgb8(std::numeric_limits<float>::quiet_NaN()), 0);
  EXPECT_EQ(to_srgb8(std::numeric_limits<float>::infinity()), 0);
  EXPECT_EQ(to_srgb8(-std::numeric_limits<float>::infinity()), 0);
  EXPECT_EQ(srgb_to_linear(std::numeric_limits<float>::quiet_NaN()), 0.0f);
}

TEST(ToneMap, CurvesAreInverse) {
  for (int i = 0; i <= 255; ++i) {
    const float linear = srgb_to_linear(static_cast<float>(i) / 255.0f);
    EXPECT_EQ(to_srgb8(linear), i) << i;
  }
  EXPECT_NEAR(srgb_to_linear(0.5f), 0.21404114f, 1e-6f);
  EXPECT_NEAR(srgb_to_linear(0.04045f), 0.04045f / 12.92f, 1e-9f);  // linear segment edge
  EXPECT_NEAR(linear_to_srgb(0.5f), 0.7353569f, 1e-6f);
}

TEST(ToneMap, ExposureIsInStops) {
  EXPECT_FLOAT_EQ(ToneMap{}.scale(), 1.0f);
  EXPECT_FLOAT_EQ(ToneMap{2.0f}.scale(), 4.0f);
  EXPECT_FLOAT_EQ(ToneMap{-1.0f}.scale(), 0.5f);
}

}  // namespace
}  // namespace obscura
