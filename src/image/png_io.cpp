// PNG reading and writing with libpng. libpng reports errors by longjmp, so the reading code keeps
// every object with a destructor outside the function that calls setjmp.
#include <png.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>

#include "core/atomic_file.h"
#include "core/error.h"
#include "image/image_io.h"

namespace obscura {

namespace {

// Larger images are refused before allocation, so a corrupt header cannot exhaust memory.
constexpr uint64_t max_png_pixels = uint64_t(1) << 28;

struct PngErrors {
  char message[256] = "";
};

struct PngSource {
  const uint8_t* data;
  size_t size;
  size_t offset = 0;
};

struct PngDecoded {
  uint32_t width = 0, height = 0;
  int bit_depth = 8;
  std::vector<uint8_t> data;
  std::vector<png_bytep> rows;
};

void on_error(png_structp png, png_const_charp message) {
  auto* errors = static_cast<PngErrors*>(png_get_error_ptr(png));
  std::snprintf(errors->message, sizeof(errors->message), "%s", message);
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}  // the library never prints

void read_from_memory(png_structp png, png_bytep out, size_t count) {
  auto* source = static_cast<PngSource*>(png_get_io_ptr(png));
  if (count > source->size - source->offset) png_error(png, "unexpected end of file");
  std::memcpy(out, source->data + source->offset, count);
  source->offset += count;
}

// Returns false after a libpng error (message in the error pointer). Nothing here may need a
// destructor: the longjmp lands on this frame's setjmp.
bool decode_guarded(png_structp png, png_infop info, PngDecoded& out, bool& too_large) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_info(png, info);
  const int colour_type = png_get_color_type(png, info);
  // Normalise everything to 8- or 16-bit RGB: palettes and low-bit grey expand, alpha is dropped.
  if (colour_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (colour_type == PNG_COLOR_TYPE_GRAY && png_get_bit_depth(png, info) < 8) png_set_expand_gray_1_2_4_to_8(png);
  png_set_strip_alpha(png);  // also covers the alpha a palette's tRNS would add
  if (!(colour_type & PNG_COLOR_MASK_COLOR)) png_set_gray_to_rgb(png);
  png_read_update_info(png, info);
  out.width = png_get_image_width(png, info);
  out.height = png_get_image_height(png, info);
  out.bit_depth = png_get_bit_depth(png, info);
  if (uint64_t(out.width) * out.height > max_png_pixels || png_get_channels(png, info) != 3) {
    too_large = true;
    return false;
  }
  const size_t row_bytes = png_get_rowbytes(png, info);
  out.data.resize(row_bytes * out.height);
  out.rows.resize(out.height);
  for (uint32_t y = 0; y < out.height; ++y) out.rows[y] = out.data.data() + y * row_bytes;
  png_read_image(png, out.rows.data());
  return true;
}

struct ReadStructs {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~ReadStructs() { png_destroy_read_struct(&png, info ? &info : nullptr, nullptr); }
};

}  // namespace

Image read_png(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open image");
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < 8 || png_sig_cmp(bytes.data(), 0, 8) != 0) throw InputError(path, "", "not a PNG file");

  PngErrors errors;
  PngSource source{bytes.data(), bytes.size()};
  PngDecoded decoded;
  ReadStructs structs;
  structs.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &errors, on_error, on_warning);
  if (!structs.png) throw SystemError("libpng: cannot create read struct");
  structs.info = png_create_info_struct(structs.png);
  if (!structs.info) throw SystemError("libpng: cannot create info struct");
  png_set_read_fn(structs.png, &source, read_from_memory);
  bool too_large = false;
  if (!decode_guarded(structs.png, structs.info, decoded, too_large)) {
    if (too_large) throw InputError(path, "", "PNG image is too large or has an unsupported layout");
    throw InputError(path, "", std::string("cannot read PNG: ") + errors.message);
  }

  Image image(static_cast<int>(decoded.width), static_cast<int>(decoded.height));
  ImageLayer& layer = image.add_layer("rgb");
  const bool wide = decoded.bit_depth == 16;
  for (uint32_t y = 0; y < decoded.height; ++y) {
    const uint8_t* row = decoded.rows[y];
    for (uint32_t x = 0; x < decoded.width; ++x) {
      Rgb& pixel = layer.pixels[size_t(y) * decoded.width + x];
      for (int c = 0; c < 3; ++c) {
        const size_t i = size_t(x) * 3 + size_t(c);
        // 16-bit samples are big-endian in the file and libpng leaves them so.
        const float encoded = wide ? float((row[2 * i] << 8) | row[2 * i + 1]) / 65535.0f : float(row[i]) / 255.0f;
        pixel[c] = srgb_to_linear(encoded);
      }
    }
  }
  return image;
}

std::vector<uint8_t> encode_png(const Image& image, const std::string& layer_name, PngEncoding encoding,
                                const std::string& what, const ToneMap& tone) {
  const ImageLayer* layer = image.find(layer_name);
  if (!layer) throw InputError(what, "", "image has no layer '" + layer_name + "'");
  if (image.width <= 0 || image.height <= 0) throw InputError(what, "", "cannot write an empty image");
  if (layer->pixels.size() != image.pixel_count())
    throw InputError(what, "", "layer '" + layer_name + "' has the wrong size");
  const float scale = tone.scale();
  const size_t samples = image.pixel_count() * 3;
  std::vector<uint8_t> bytes8;
  std::vector<uint16_t> bytes16;
  const auto clamp01 = [](float v) { return v > 0 ? (v < 1 ? v : 1.0f) : 0.0f; };  // NaN -> 0
  if (encoding == PngEncoding::Linear16) bytes16.resize(samples);
  else bytes8.resize(samples);
  for (size_t i = 0; i < layer->pixels.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      const float v = layer->pixels[i][c] * scale;
      const size_t k = i * 3 + size_t(c);
      if (encoding == PngEncoding::Srgb8) bytes8[k] = to_srgb8(v);
      else if (encoding == PngEncoding::Linear8) bytes8[k] = static_cast<uint8_t>(clamp01(v) * 255.0f + 0.5f);
      else bytes16[k] = static_cast<uint16_t>(clamp01(v) * 65535.0f + 0.5f);
    }
  }
  // The simplified API does its own error recovery and never prints. It tags 8-bit files sRGB
  // and 16-bit ("linear") files gamma 1.0.
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = encoding == PngEncoding::Linear16 ? PNG_FORMAT_LINEAR_RGB : PNG_FORMAT_RGB;
  const void* buffer = encoding == PngEncoding::Linear16 ? static_cast<const void*>(bytes16.data()) : bytes8.data();
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&png, nullptr, &size, 0, buffer, 0, nullptr)) {
    const std::string message = png.message;
    png_image_free(&png);
    throw InputError(what, "", "cannot encode PNG: " + message);
  }
  std::vector<uint8_t> out(size);
  if (!png_image_write_to_memory(&png, out.data(), &size, 0, buffer, 0, nullptr)) {
    const std::string message = png.message;
    png_image_free(&png);
    throw InputError(what, "", "cannot encode PNG: " + message);
  }
  out.resize(size);
  return out;
}

void write_png(const std::string& path, const Image& image, const std::string& layer, PngEncoding encoding,
               const ToneMap& tone) {
  const std::vector<uint8_t> bytes = encode_png(image, layer, encoding, path, tone);
  write_file_atomically(path, std::string(bytes.begin(), bytes.end()));
}

void write_png(const std::string& path, const Image& image, const std::string& layer_name, const ToneMap& tone) {
  const ImageLayer* layer = image.find(layer_name);
  if (!layer) throw InputError(path, "", "image has no layer '" + layer_name + "'");
  if (image.width <= 0 || image.height <= 0) throw InputError(path, "", "cannot write an empty image");
  if (layer->pixels.size() != image.pixel_count())
    throw InputError(path, "", "layer '" + layer_name + "' has the wrong size");

  const float scale = tone.scale();
  std::vector<uint8_t> encoded(image.pixel_count() * 3);
  for (size_t i = 0; i < layer->pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) encoded[i * 3 + size_t(c)] = to_srgb8(layer->pixels[i][c] * scale);

  write_atomically(path, [&](const std::string& temp) {
    // The simplified API does its own error recovery and never prints; it also tags the file sRGB.
    png_image png;
    std::memset(&png, 0, sizeof(png));
    png.version = PNG_IMAGE_VERSION;
    png.width = static_cast<png_uint_32>(image.width);
    png.height = static_cast<png_uint_32>(image.height);
    png.format = PNG_FORMAT_RGB;
    if (!png_image_write_to_file(&png, temp.c_str(), 0, encoded.data(), 0, nullptr)) {
      const std::string message = png.message;
      png_image_free(&png);
      throw SystemError(path + ": cannot write PNG: " + message);  // the image itself was checked above
    }
  });
}

}  // namespace obscura
