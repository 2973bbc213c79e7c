#include "image/image_diff.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.h"

namespace obscura {
namespace {

Image single(const std::string& name, std::vector<Rgb> pixels, int width, int height) {
  Image image(width, height);
  image.add_layer(name).pixels = std::move(pixels);
  return image;
}

TEST(ImageDiff, IdenticalImagesHaveZeroError) {
  const Image a = single("rgb", {Rgb(0.1f, 0.2f, 0.3f), Rgb(4, 5, 6)}, 2, 1);
  const auto d = diff_images(a, a);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].mse, 0.0);
  EXPECT_EQ(d[0].rmse, 0.0);
  EXPECT_EQ(d[0].mean_relative_error, 0.0);
  EXPECT_EQ(d[0].pixels, 2u);
}

TEST(ImageDiff, MatchesHandComputedValues) {
  // Differences: pixel 0 (1, 0, 0), pixel 1 (0, 2, 0) -> squared sum 5 over 6 samples.
  const Image a = single("beauty", {Rgb(1, 0, 0), Rgb(1, 3, 1)}, 2, 1);
  const Image b = single("rgb", {Rgb(0, 0, 0), Rgb(1, 1, 1)}, 2, 1);
  const auto d = diff_images(a, b);
  ASSERT_EQ(d.size(), 1u);  // single layers compare whatever their names
  EXPECT_EQ(d[0].layer, "beauty");
  EXPECT_DOUBLE_EQ(d[0].mse, 5.0 / 6.0);
  EXPECT_DOUBLE_EQ(d[0].rmse, std::sqrt(5.0 / 6.0));
  // Pixel 0: (1 / 0.01) / 3; pixel 1: (2 / 1.01) / 3; mean of the two.
  const double float_b = double(1.0f);  // b's channels are exactly 1
  EXPECT_NEAR(d[0].mean_relative_error, ((1.0 / 0.01) / 3 + (2.0 / (float_b + 0.01)) / 3) / 2, 1e-12);
}

TEST(ImageDiff, MatchesLayersByName) {
  Image a(1, 1), b(1, 1);
  a.add_layer("rgb").pixels[0] = Rgb(1);
  a.add_layer("albedo").pixels[0] = Rgb(0.5f);
  a.add_layer("only_a");
  b.add_layer("albedo").pixels[0] = Rgb(0.25f);
  b.add_layer("rgb").pixels[0] = Rgb(1);
  const auto d = diff_images(a, b);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].layer, "rgb");
  EXPECT_EQ(d[0].mse, 0.0);
  EXPECT_EQ(d[1].layer, "albedo");
  EXPECT_DOUBLE_EQ(d[1].mse, 0.0625);
}

TEST(ImageDiff, SkipsAndCountsNonFinitePixels) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Image a = single("rgb", {Rgb(nan, 0, 0), Rgb(2, 2, 2), Rgb(0)}, 3, 1);
  const Image b = single("rgb", {Rgb(0), Rgb(1, 1, 1), Rgb(std::numeric_limits<float>::infinity())}, 3, 1);
  const auto d = diff_images(a, b);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].pixels, 1u);
  EXPECT_EQ(d[0].nonfinite, 2u);
  EXPECT_DOUBLE_EQ(d[0].mse, 1.0);
}

TEST(ImageDiff, AllSkippedGivesNaN) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Image a = single("rgb", {Rgb(nan)}, 1, 1);
  const auto d = diff_images(a, a);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].pixels, 0u);
  EXPECT_TRUE(std::isnan(d[0].mse));
}

TEST(ImageDiff, SizeMismatchThrows) {
  try {
    diff_images(Image(2, 3), Image(3, 2));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "image sizes differ: 2x3 vs 3x2");
  }
}

}  // namespace
}  // namespace obscura
