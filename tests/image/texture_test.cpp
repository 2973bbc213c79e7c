#include "image/texture.h"

#include <gtest/gtest.h>
#include <png.h>

#include <cstring>
#include <fstream>

#include "core/error.h"
#include "image/image_io.h"
#include "image/tone_map.h"
#include "temp_dir.h"

namespace obscura {
namespace {

// 2x2 texture; row 0 is the top of the file, so v = 0.75 samples row 0 and v = 0.25 row 1.
//   top:    a b
//   bottom: c d
Texture two_by_two() { return Texture(2, 2, {Rgb(1, 0, 0), Rgb(0, 1, 0), Rgb(0, 0, 1), Rgb(1, 1, 1)}); }

void expect_rgb_near(Rgb got, Rgb want, float tolerance = 1e-6f) {
  EXPECT_NEAR(got.r, want.r, tolerance);
  EXPECT_NEAR(got.g, want.g, tolerance);
  EXPECT_NEAR(got.b, want.b, tolerance);
}

TEST(Texture, AverageOfTexels) {
  expect_rgb_near(two_by_two().average(), Rgb(0.5f, 0.5f, 0.5f));
  EXPECT_FALSE(two_by_two().has_alpha());
}

TEST(Texture, BilinearAtTexelCentres) {
  const Texture t = two_by_two();
  expect_rgb_near(t.lookup({0.25f, 0.75f}), Rgb(1, 0, 0));
  expect_rgb_near(t.lookup({0.75f, 0.75f}), Rgb(0, 1, 0));
  expect_rgb_near(t.lookup({0.25f, 0.25f}), Rgb(0, 0, 1));
  expect_rgb_near(t.lookup({0.75f, 0.25f}), Rgb(1, 1, 1));
}

TEST(Texture, BilinearAtMidpoints) {
  const Texture t = two_by_two();
  expect_rgb_near(t.lookup({0.5f, 0.75f}), Rgb(0.5f, 0.5f, 0));    // between a and b
  expect_rgb_near(t.lookup({0.25f, 0.5f}), Rgb(0.5f, 0, 0.5f));    // between a and c
  expect_rgb_near(t.lookup({0.5f, 0.5f}), Rgb(0.5f, 0.5f, 0.5f));  // all four
}

TEST(Texture, WrapsInBothDirections) {
  const Texture t = two_by_two();
  // u = 0 lies halfway between the last and first columns, likewise v = 0 between the rows.
  expect_rgb_near(t.lookup({0.0f, 0.75f}), Rgb(0.5f, 0.5f, 0));
  expect_rgb_near(t.lookup({0.25f, 0.0f}), Rgb(0.5f, 0, 0.5f));
  expect_rgb_near(t.lookup({1.25f, 0.75f}), Rgb(1, 0, 0));
  expect_rgb_near(t.lookup({-0.75f, -1.25f}), Rgb(1, 0, 0));
  expect_rgb_near(t.lookup({3.75f, 5.25f}), Rgb(1, 1, 1));
}

TEST(Texture, AlphaDefaultsToOpaqueAndInterpolates) {
  EXPECT_EQ(two_by_two().alpha({0.3f, 0.3f}), 1.0f);
  const Texture t(2, 1, {Rgb(1), Rgb(1)}, {0.0f, 1.0f});
  EXPECT_NEAR(t.alpha({0.25f, 0.5f}), 0.0f, 1e-6f);
  EXPECT_NEAR(t.alpha({0.5f, 0.5f}), 0.5f, 1e-6f);
}

TEST(Texture, MismatchedDataThrows) {
  EXPECT_THROW(Texture(2, 2, {Rgb(1)}), InputError);
  EXPECT_THROW(Texture(1, 1, {Rgb(1)}, {0.5f, 0.5f}), InputError);
}

std::vector<uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Texture, DecodesOwnPngAsLinear) {
  test::TempDir dir;
  Image image(2, 1);
  image.add_layer("rgb");
  image.at(0, 0, 0) = Rgb(0.5f, 0.0f, 1.0f);
  image.at(0, 1, 0) = Rgb(0.2f, 0.04f, 0.8f);
  const std::string path = dir.file("t.png");
  write_png(path, image, "rgb", {});
  const Texture t = load_texture(path);
  ASSERT_EQ(t.width(), 2);
  ASSERT_EQ(t.height(), 1);
  EXPECT_FALSE(t.has_alpha());
  // The decoded value is exactly the linear value of the 8-bit code that was written.
  for (int x = 0; x < 2; ++x) {
    const Rgb written = image.at(0, x, 0);
    const Rgb got = t.lookup({(static_cast<float>(x) + 0.5f) / 2, 0.5f});
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], srgb_to_linear(to_srgb8(written[c]) / 255.0f), 1e-6f);
  }
}

TEST(Texture, KeepsAlphaOfRgbaPng) {
  // 2x1 RGBA written directly with libpng: alpha 0 and 255 (linear), colour sRGB 128.
  const uint8_t pixels[8] = {128, 128, 128, 0, 128, 128, 128, 255};
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  png.width = 2;
  png.height = 1;
  png.format = PNG_FORMAT_RGBA;
  png_alloc_size_t size = 0;
  ASSERT_TRUE(png_image_write_to_memory(&png, nullptr, &size, 0, pixels, 0, nullptr));
  std::vector<uint8_t> bytes(size);
  ASSERT_TRUE(png_image_write_to_memory(&png, bytes.data(), &size, 0, pixels, 0, nullptr));
  bytes.resize(size);

  const Texture t = decode_texture(bytes, "rgba.png");
  ASSERT_TRUE(t.has_alpha());
  EXPECT_NEAR(t.alpha({0.25f, 0.5f}), 0.0f, 1e-6f);
  EXPECT_NEAR(t.alpha({0.75f, 0.5f}), 1.0f, 1e-6f);
  EXPECT_NEAR(t.alpha({0.5f, 0.5f}), 0.5f, 1e-6f);
  EXPECT_NEAR(t.lookup({0.25f, 0.5f}).g, srgb_to_linear(128.0f / 255.0f), 1e-6f);
}

TEST(Texture, GarbageThrowsInputError) {
  const std::vector<uint8_t> garbage = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  try {
    decode_texture(garbage, "garbage.png");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "garbage.png");
  }
  EXPECT_THROW(decode_texture({}, "empty.png"), InputError);
}

TEST(Texture, TruncatedPngThrowsInputError) {
  test::TempDir dir;
  Image image(16, 16);
  image.add_layer("rgb");
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) image.at(0, x, y) = Rgb(x / 16.0f, y / 16.0f, 0.3f);
  write_png(dir.file("t.png"), image, "rgb", {});
  std::vector<uint8_t> bytes = read_bytes(dir.file("t.png"));
  bytes.resize(bytes.size() / 2);
  EXPECT_THROW(decode_texture(bytes, "truncated.png"), InputError);
}

TEST(Texture, MissingFileThrowsInputError) {
  try {
    load_texture("/nonexistent/texture.png");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/texture.png");
    EXPECT_NE(std::string(e.what()).find("cannot open texture"), std::string::npos);
  }
}

}  // namespace
}  // namespace obscura
