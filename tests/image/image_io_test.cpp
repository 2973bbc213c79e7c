#include "image/image_io.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <gtest/gtest.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "image/texture.h"
#include "temp_dir.h"

namespace obscura {
namespace {

namespace fs = std::filesystem;

// Three layers with distinct, non-representable-in-half values so a lossy path would show.
Image three_layers(int width, int height) {
  Image image(width, height);
  for (const char* name : {"colour", "albedo", "normal"}) image.add_layer(name);
  for (size_t l = 0; l < 3; ++l)
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x)
        image.at(l, x, y) = Rgb(0.1234567f * float(x + 1) + float(l), -0.7654321f * float(y),
                                1e-7f * float(x * y + 1) + 1000.0f * float(l));
  return image;
}

std::vector<char> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& path, const std::vector<char>& bytes, size_t count) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(count));
}

size_t file_count(const fs::path& dir) {
  return static_cast<size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(Image, LayersAreZeroFilledAndFindable) {
  Image image(3, 2);
  image.add_layer("a");
  image.add_layer("b").pixels[5] = Rgb(1, 2, 3);
  ASSERT_EQ(image.layers.size(), 2u);
  EXPECT_EQ(image.layers[0].pixels.size(), 6u);
  EXPECT_EQ(image.at(0, 2, 1), Rgb(0));
  EXPECT_EQ(image.at(1, 2, 1), Rgb(1, 2, 3));
  ASSERT_NE(image.find("b"), nullptr);
  EXPECT_EQ(image.find("b")->name, "b");
  EXPECT_EQ(image.find("missing"), nullptr);
  EXPECT_THROW(image.add_layer("a"), InputError);
  EXPECT_THROW(image.add_layer(""), InputError);
}

TEST(ImageIo, ExrRoundTripsThreeLayersExactly) {
  test::TempDir dir;
  const Image image = three_layers(7, 5);
  const std::string path = dir.file("layers.exr");
  write_image(path, image);
  const Image back = read_image(path);
  ASSERT_EQ(back.width, 7);
  ASSERT_EQ(back.height, 5);
  ASSERT_EQ(back.layers.size(), 3u);
  for (size_t l = 0; l < 3; ++l) {
    EXPECT_EQ(back.layers[l].name, image.layers[l].name);  // order kept, not alphabetical
    EXPECT_EQ(back.layers[l].pixels, image.layers[l].pixels) << image.layers[l].name;
  }
}

// Writes an EXR the way other tools do: no layer-order attribute, channels of our choosing.
void write_foreign_exr(const std::string& path, const std::vector<std::string>& channel_names, int width, int height,
                       std::vector<std::vector<float>>& data) {
  Imf::Header header(width, height);
  Imf::FrameBuffer frame;
  data.assign(channel_names.size(), std::vector<float>(size_t(width * height)));
  for (size_t i = 0; i < channel_names.size(); ++i) {
    for (size_t p = 0; p < data[i].size(); ++p) data[i][p] = float(i * 100 + p);
    header.channels().insert(channel_names[i], Imf::Channel(Imf::FLOAT));
    frame.insert(channel_names[i], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(data[i].data()), sizeof(float),
                                              sizeof(float) * size_t(width)));
  }
  Imf::OutputFile file(path.c_str(), header);
  file.setFrameBuffer(frame);
  file.writePixels(height);
}

TEST(ImageIo, ExrPlainChannelsAreTheFirstLayer) {
  test::TempDir dir;
  const Image image = three_layers(4, 3);
  write_exr(dir.file("ours.exr"), image);
  // What other tools see by default: plain R, G, B hold the first layer; named layers exist too.
  Imf::InputFile file(dir.file("ours.exr").c_str());
  EXPECT_EQ(file.header().compression(), Imf::ZIP_COMPRESSION);
  for (const char* channel : {"R", "G", "B", "colour.R", "albedo.G", "normal.B"}) {
    const Imf::Channel* info = file.header().channels().findChannel(channel);
    ASSERT_NE(info, nullptr) << channel;
    EXPECT_EQ(info->type, Imf::FLOAT) << channel;
  }
  std::vector<float> green(12);
  Imf::FrameBuffer frame;
  frame.insert("G", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(green.data()), sizeof(float), sizeof(float) * 4));
  file.setFrameBuffer(frame);
  file.readPixels(0, 2);
  for (size_t i = 0; i < green.size(); ++i) EXPECT_EQ(green[i], image.layers[0].pixels[i].g);
}

TEST(ImageIo, ForeignExrLayers) {
  test::TempDir dir;
  std::vector<std::vector<float>> data;
  // Plain RGB plus a named layer: plain becomes "rgb", first.
  write_foreign_exr(dir.file("a.exr"), {"albedo.B", "albedo.G", "albedo.R", "B", "G", "R", "depth.Z"}, 2, 2, data);
  Image a = read_image(dir.file("a.exr"));
  ASSERT_EQ(a.layers.size(), 2u);
  EXPECT_EQ(a.layers[0].name, "rgb");
  EXPECT_EQ(a.layers[1].name, "albedo");
  EXPECT_EQ(a.at(0, 1, 0), Rgb(501, 401, 301));
  EXPECT_EQ(a.at(1, 1, 1), Rgb(203, 103, 3));
  // Only plain RGB: just "rgb".
  write_foreign_exr(dir.file("b.exr"), {"B", "G", "R"}, 1, 1, data);
  Image b = read_image(dir.file("b.exr"));
  ASSERT_EQ(b.layers.size(), 1u);
  EXPECT_EQ(b.layers[0].name, "rgb");
  EXPECT_EQ(b.at(0, 0, 0), Rgb(200, 100, 0));
  // A named layer called "rgb" wins over the plain channels.
  write_foreign_exr(dir.file("c.exr"), {"B", "G", "R", "rgb.B", "rgb.G", "rgb.R"}, 1, 1, data);
  Image c = read_image(dir.file("c.exr"));
  ASSERT_EQ(c.layers.size(), 1u);
  EXPECT_EQ(c.at(0, 0, 0), Rgb(500, 400, 300));
  // Luminance only: grey "rgb". Nothing usable: an error.
  write_foreign_exr(dir.file("d.exr"), {"Y"}, 1, 1, data);
  EXPECT_EQ(read_image(dir.file("d.exr")).at(0, 0, 0), Rgb(0));
  write_foreign_exr(dir.file("e.exr"), {"Z"}, 1, 1, data);
  EXPECT_THROW(read_image(dir.file("e.exr")), InputError);
}

TEST(ImageIo, PngRoundTripWithinOneCode) {
  test::TempDir dir;
  Image image(16, 8);
  image.add_layer("rgb");
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x)
      image.at(0, x, y) = Rgb(float(x) / 15.0f, float(y) / 7.0f, 0.5f * float(x + y) / 21.0f);
  const std::string path = dir.file("image.png");
  write_image(path, image);
  const Image back = read_image(path);
  ASSERT_EQ(back.width, 16);
  ASSERT_EQ(back.height, 8);
  ASSERT_EQ(back.layers.size(), 1u);
  EXPECT_EQ(back.layers[0].name, "rgb");
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x)
      for (int c = 0; c < 3; ++c) {
        const float want = linear_to_srgb(image.at(0, x, y)[c]);
        const float got = linear_to_srgb(back.at(0, x, y)[c]);
        EXPECT_NEAR(got, want, 0.5f / 255.0f + 1e-6f) << x << "," << y << "," << c;
      }
}

TEST(ImageIo, PngAppliesExposure) {
  test::TempDir dir;
  Image image(1, 1);
  image.add_layer("rgb").pixels[0] = Rgb(0.25f);
  write_png(dir.file("e.png"), image, "rgb", ToneMap{1.0f});
  EXPECT_NEAR(read_image(dir.file("e.png")).at(0, 0, 0).r, srgb_to_linear(188 / 255.0f), 1e-6f);
}

TEST(ImageIo, Reads16BitGreyAlphaPng) {
  test::TempDir dir;
  // Grey + alpha, 16 bit, written with libpng's simplified API (linear formats are 16-bit).
  const uint16_t pixels[4] = {0, 65535, 65535, 0};
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  png.width = 2;
  png.height = 1;
  png.format = PNG_FORMAT_LINEAR_Y_ALPHA;
  ASSERT_TRUE(png_image_write_to_file(&png, dir.file("g.png").c_str(), 0, pixels, 0, nullptr));
  const Image back = read_image(dir.file("g.png"));
  ASSERT_EQ(back.width, 2);
  EXPECT_EQ(back.at(0, 0, 0), Rgb(0));
  EXPECT_NEAR(back.at(0, 1, 0).g, 1.0f, 1e-6f);
}

TEST(ImageIo, TruncatedPngThrowsInputError) {
  test::TempDir dir;
  const Image image = three_layers(32, 32);
  write_png(dir.file("full.png"), image, "colour", {});
  const std::vector<char> bytes = read_bytes(dir.file("full.png"));
  for (size_t size : {size_t(0), size_t(7), size_t(8), size_t(20), size_t(40), bytes.size() / 2, bytes.size() - 20}) {
    write_bytes(dir.file("cut.png"), bytes, size);
    try {
      read_image(dir.file("cut.png"));
      FAIL() << "truncated to " << size << " bytes was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), dir.file("cut.png"));
    }
  }
}

TEST(ImageIo, TruncatedExrThrowsInputError) {
  test::TempDir dir;
  const Image image = three_layers(64, 64);
  write_exr(dir.file("full.exr"), image);
  const std::vector<char> bytes = read_bytes(dir.file("full.exr"));
  for (size_t size : {size_t(4), size_t(100), bytes.size() / 2, bytes.size() - 10}) {
    write_bytes(dir.file("cut.exr"), bytes, size);
    try {
      read_image(dir.file("cut.exr"));
      FAIL() << "truncated to " << size << " bytes was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), dir.file("cut.exr"));
    }
  }
}

// A header attribute that declares more bytes than the file has left is refused, naming it, before
// OpenEXR allocates the declared size (fuzzing: a 1,434-byte file declared an 847 MB attribute).
TEST(ImageIo, ExrAttributeLargerThanTheFileIsRefused) {
  test::TempDir dir;
  {
    Imf::Header header(2, 2);
    header.insert("note", Imf::StringAttribute(std::string(64, 'x')));
    header.channels().insert("Y", Imf::Channel(Imf::FLOAT));
    std::vector<float> y(4, 0.5f);
    Imf::FrameBuffer frame;
    frame.insert("Y", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(y.data()), sizeof(float), 2 * sizeof(float)));
    Imf::OutputFile file(dir.file("note.exr").c_str(), header);
    file.setFrameBuffer(frame);
    file.writePixels(2);
  }
  EXPECT_EQ(read_image(dir.file("note.exr")).at(0, 1, 1), Rgb(0.5f)) << "an honest attribute reads";
  std::vector<char> bytes = read_bytes(dir.file("note.exr"));
  const std::string key("note\0string\0", 12);
  const auto at = std::search(bytes.begin(), bytes.end(), key.begin(), key.end());
  ASSERT_NE(at, bytes.end());
  const size_t size_at = size_t(at - bytes.begin()) + key.size();
  for (const int32_t declared : {int32_t(1) << 30, int32_t(-5)}) {
    std::memcpy(&bytes[size_at], &declared, sizeof declared);  // little-endian, as EXR stores it
    write_bytes(dir.file("lying.exr"), bytes, bytes.size());
    const std::clock_t start = std::clock();
    try {
      read_image(dir.file("lying.exr"));
      ADD_FAILURE() << "an attribute of " << declared << " bytes was accepted";
    } catch (const InputError& e) {
      // Refused from the header alone: OpenEXR filling a 1 GB string took 7 s of CPU.
      EXPECT_LT(double(std::clock() - start) / CLOCKS_PER_SEC, 1.0) << declared;
      EXPECT_EQ(e.file(), dir.file("lying.exr"));
      const std::string message = e.what();
      EXPECT_NE(message.find("attribute 'note'"), std::string::npos) << message;
      EXPECT_NE(message.find("declares " + std::to_string(declared) + " bytes"), std::string::npos) << message;
    }
  }
}

TEST(ImageIo, CorruptBytesThrowInputError) {
  test::TempDir dir;
  const Image image = three_layers(16, 16);
  for (const char* name : {"c.png", "c.exr"}) {
    write_image(dir.file(name), image);
    std::vector<char> bytes = read_bytes(dir.file(name));
    for (size_t i = 40; i < bytes.size(); i += 7) bytes[i] = static_cast<char>(bytes[i] ^ 0x5a);
    write_bytes(dir.file(name), bytes, bytes.size());
    EXPECT_THROW(read_image(dir.file(name)), InputError) << name;
  }
}

TEST(ImageIo, MissingAndUnknownFilesThrowInputError) {
  test::TempDir dir;
  EXPECT_THROW(read_image(dir.file("missing.exr")), InputError);
  write_bytes(dir.file("notes.txt"), {'h', 'e', 'l', 'l', 'o'}, 5);
  EXPECT_THROW(read_image(dir.file("notes.txt")), InputError);
  try {
    write_image(dir.file("out.jpg"), three_layers(2, 2));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown image format (use .png or .exr)"), std::string::npos);
  }
}

TEST(ImageIo, NonexistentDirectoryThrowsAndLeavesNoFile) {
  test::TempDir dir;
  const Image image = three_layers(4, 4);
  for (const char* name : {"missing/out.png", "missing/out.exr"}) {
    EXPECT_THROW(write_image(dir.file(name), image), SystemError) << name;
    EXPECT_FALSE(fs::exists(dir.file(name)));
  }
  EXPECT_EQ(file_count(dir.path()), 0u);
}

TEST(ImageIo, FailedWriteLeavesNoTemporary) {
  test::TempDir dir;
  EXPECT_THROW(write_png(dir.file("x.png"), three_layers(4, 4), "no such layer", {}), InputError);
  EXPECT_THROW(write_exr(dir.file("x.exr"), Image(0, 0)), InputError);
  EXPECT_EQ(file_count(dir.path()), 0u);
}

}  // namespace
}  // namespace obscura

namespace obscura {
namespace {

// A fixed-seed mutation sweep (a poor man's fuzzer, meaningful under the asan preset): every
// damaged file must either decode or raise InputError, never crash or throw anything else.
TEST(ImageIo, MutatedFilesNeverCrash) {
  test::TempDir dir;
  const Image image = three_layers(24, 16);
  uint64_t state = 12345;
  const auto next = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<size_t>(state >> 33);
  };
  for (const char* name : {"m.png", "m.exr"}) {
    write_image(dir.file(name), image);
    const std::vector<char> original = read_bytes(dir.file(name));
    for (int trial = 0; trial < 150; ++trial) {
      std::vector<char> bytes = original;
      const size_t flips = 1 + next() % 8;
      for (size_t f = 0; f < flips; ++f) bytes[next() % bytes.size()] = static_cast<char>(next());
      const size_t size = trial % 3 == 0 ? next() % bytes.size() : bytes.size();
      write_bytes(dir.file(name), bytes, size);
      try {
        read_image(dir.file(name));
      } catch (const InputError&) {
      }
      try {
        decode_texture(std::vector<uint8_t>(bytes.begin(), bytes.begin() + std::ptrdiff_t(size)), name);
      } catch (const InputError&) {
      }
    }
  }
}

}  // namespace
}  // namespace obscura
