// OpenEXR reading and writing. OpenEXR reports every problem by throwing std::exception subclasses;
// they are converted to InputError naming the file.
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringVectorAttribute.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <set>
#include <utility>

#include "core/atomic_file.h"
#include "core/error.h"
#include "image/image_io.h"

namespace obscura {

namespace {

// Marks files written by write_exr and records the layer order (EXR sorts channels by name).
constexpr char layer_order_attribute[] = "obscuraLayers";
constexpr int64_t max_exr_pixels = int64_t(1) << 28;
constexpr const char* rgb_suffixes[3] = {".R", ".G", ".B"};
constexpr const char* plain_rgb[3] = {"R", "G", "B"};

char* channel_base(const ImageLayer& layer, int c) {
  // OpenEXR's Slice takes char* for both directions; writing never modifies the pixels.
  return reinterpret_cast<char*>(const_cast<float*>(&layer.pixels.front().r) + c);
}

void insert_float_slice(Imf::FrameBuffer& frame, const std::string& channel, const ImageLayer& layer, int c,
                        const Imath::Box2i& window) {
  frame.insert(channel, Imf::Slice::Make(Imf::FLOAT, channel_base(layer, c), window, sizeof(Rgb), 0));
}

}  // namespace

void write_exr(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0) throw InputError(path, "", "cannot write an empty image");
  if (image.layers.empty()) throw InputError(path, "", "image has no layers");
  std::set<std::string> names;
  for (const ImageLayer& layer : image.layers) {
    if (layer.name.empty() || !names.insert(layer.name).second)
      throw InputError(path, "", "image layer names must be unique and non-empty ('" + layer.name + "')");
    if (layer.pixels.size() != image.pixel_count())
      throw InputError(path, "", "layer '" + layer.name + "' has the wrong size");
  }

  Imf::Header header(image.width, image.height);
  header.compression() = Imf::ZIP_COMPRESSION;
  // Level 1: noisy float AOVs barely compress better at higher levels, and level 4 (the default)
  // took longer than an 8 spp render of the Cornell box.
  header.zipCompressionLevel() = 1;
  const Imath::Box2i window = header.dataWindow();
  Imf::FrameBuffer frame;
  Imf::StringVector order;
  for (int c = 0; c < 3; ++c) {
    header.channels().insert(plain_rgb[c], Imf::Channel(Imf::FLOAT));
    insert_float_slice(frame, plain_rgb[c], image.layers.front(), c, window);
  }
  for (const ImageLayer& layer : image.layers) {
    order.push_back(layer.name);
    for (int c = 0; c < 3; ++c) {
      const std::string channel = layer.name + rgb_suffixes[c];
      header.channels().insert(channel, Imf::Channel(Imf::FLOAT));
      insert_float_slice(frame, channel, layer, c, window);
    }
  }
  header.insert(layer_order_attribute, Imf::StringVectorAttribute(order));

  write_atomically(path, [&](const std::string& temp) {
    try {
      Imf::OutputFile file(temp.c_str(), header);
      file.setFrameBuffer(frame);
      file.writePixels(image.height);
    } catch (const std::exception& e) {
      throw SystemError(path + ": cannot write EXR: " + e.what());  // the image itself was checked above
    }
  });
}

namespace {

// The header's data window against the bytes that can hold it, before any pixel buffer exists
// (a 2 KB file declared 10^6 x 2 pixels of 18 channels: OpenEXR's line buffers alone took 9 s
// under ASan): every stored channel takes at least 2 bytes per pixel (half), which no EXR
// compression shrinks more than deflate's 1032-fold, or DWA's 64 (an 8x8 block's DC value) times that.
void check_data_window(const std::string& path, int64_t width, int64_t height, uint64_t bytes_per_pixel, bool dwa) {
  if (width <= 0 || height <= 0 || width * height > max_exr_pixels)
    throw InputError(path, "", "EXR data window is empty or too large");
  const uint64_t max_ratio = dwa ? 1032 * 64 : 1032;
  std::error_code ec;
  const uint64_t file_bytes = std::filesystem::file_size(path, ec);
  if (!ec && uint64_t(width) * uint64_t(height) * bytes_per_pixel > max_ratio * file_bytes)
    throw InputError(path, "", "EXR data window of " + std::to_string(width) + " x " + std::to_string(height) +
                                   " pixels (" + std::to_string(bytes_per_pixel) +
                                   " bytes each) cannot be stored in a file of " + std::to_string(file_bytes) + " bytes");
}

// The size OpenEXR reads for a fixed-size attribute type whatever the header declares, or 0 for
// the types whose value has the declared size.
size_t fixed_attribute_size(const std::string& type) {
  static const std::pair<const char*, size_t> sizes[] = {
      {"box2i", 16}, {"box2f", 16}, {"v2i", 8},  {"v2f", 8},      {"v2d", 16},     {"v3i", 12},
      {"v3f", 12},   {"v3d", 24},   {"int", 4},  {"float", 4},    {"double", 8},   {"rational", 8},
      {"m33f", 36},  {"m33d", 72},  {"m44f", 64}, {"m44d", 128},  {"compression", 1}, {"lineOrder", 1},
      {"envmap", 1}, {"deepImageState", 1}, {"tiledesc", 9}, {"timecode", 8}, {"keycode", 28},
      {"chromaticities", 32}};
  for (const auto& [name, size] : sizes)
    if (type == name) return size;
  return 0;
}

// Every header attribute's declared size against the bytes left after it, and against the size
// OpenEXR itself reads for it. OpenEXR allocates the declared size of a string or unknown-type
// attribute before reading the value (a 1.4 KB file declaring an 847 MB attribute), and reads a
// fixed-size type (box2i: 16 bytes) or a channel list by its content, whatever size is declared,
// so a header that lies about either is refused here, before OpenEXR allocates anything.
// Whatever else is wrong with the structure is left to OpenEXR.
void check_attribute_sizes(const std::string& path) {
  std::error_code ec;
  const uint64_t file_bytes = std::filesystem::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  unsigned char start[8];
  if (ec || !in.read(reinterpret_cast<char*>(start), sizeof start)) return;
  const uint32_t version = uint32_t(start[4]) | uint32_t(start[5]) << 8 | uint32_t(start[6]) << 16 | uint32_t(start[7]) << 24;
  const bool multipart = (version & 0x1000) != 0;
  const auto read_name = [&](std::string& out) {
    out.clear();
    for (char c; in.get(c);) {
      if (c == '\0') return true;
      if (out.size() == 255) return false;  // OpenEXR's longest name, whatever the flags say
      out += c;
    }
    return false;
  };
  const auto refuse = [&](const std::string& name, const std::string& type, uint64_t at, const std::string& why) {
    throw InputError(path, "", "EXR attribute '" + name + "' (" + type + ") at byte " + std::to_string(at) + " " + why);
  };
  const auto read_int = [&](int32_t& v) {
    unsigned char b[4];
    if (!in.read(reinterpret_cast<char*>(b), sizeof b)) return false;
    v = int32_t(uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24);
    return true;
  };
  std::string name, type, channel;
  for (;;) {  // one header per part
    bool empty = true, has_window = false, dwa = false;
    int32_t window[4] = {0, 0, 0, 0};  // min x, min y, max x, max y
    uint64_t bytes_per_pixel = 0;
    while (true) {
      if (!read_name(name)) return;
      if (name.empty()) {  // the end of this header: its pixels, before OpenEXR sizes buffers for them
        if (has_window)
          check_data_window(path, int64_t(window[2]) - window[0] + 1, int64_t(window[3]) - window[1] + 1,
                            bytes_per_pixel, dwa);
        break;
      }
      empty = false;
      int32_t declared = 0;
      if (!read_name(type) || !read_int(declared)) return;
      const int64_t size = declared;
      const auto at = static_cast<uint64_t>(in.tellg());
      if (size < 0 || uint64_t(size) > file_bytes - at)
        refuse(name, type, at, "declares " + std::to_string(size) + " bytes, but the file has " +
                                   std::to_string(file_bytes - at) + " left");
      const size_t fixed = fixed_attribute_size(type);
      if (fixed != 0 && uint64_t(size) != fixed)
        refuse(name, type, at, "declares " + std::to_string(size) + " bytes; the type has " + std::to_string(fixed));
      if (type == "chlist") {  // channels (name, pixel type, 12 bytes) up to an empty name, which ends the value
        int32_t pixel_type = 0;
        while (read_name(channel) && !channel.empty() && read_int(pixel_type)) {
          bytes_per_pixel += pixel_type == Imf::HALF ? 2 : 4;
          in.seekg(12, std::ios::cur);
        }
        if (!in || static_cast<uint64_t>(in.tellg()) != at + uint64_t(size))
          refuse(name, type, at, "declares " + std::to_string(size) + " bytes, which its channels do not fill");
        continue;
      }
      if (name == "dataWindow" && type == "box2i") {
        has_window = read_int(window[0]) && read_int(window[1]) && read_int(window[2]) && read_int(window[3]);
        continue;
      }
      if (name == "compression" && type == "compression") {
        char c = 0;
        in.get(c);
        dwa = c == Imf::DWAA_COMPRESSION || c == Imf::DWAB_COMPRESSION;
        continue;
      }
      in.seekg(size, std::ios::cur);
    }
    if (!multipart || empty) return;  // a multi-part file ends its list of headers with an empty one
  }
}

Image read_exr_file(const std::string& path) {
  check_attribute_sizes(path);
  Imf::InputFile file(path.c_str());
  const Imf::Header& header = file.header();
  const Imath::Box2i window = header.dataWindow();
  const int64_t width = int64_t(window.max.x) - window.min.x + 1;
  const int64_t height = int64_t(window.max.y) - window.min.y + 1;
  uint64_t bytes_per_pixel = 0;
  for (auto it = header.channels().begin(); it != header.channels().end(); ++it)
    bytes_per_pixel += it.channel().type == Imf::HALF ? 2 : 4;
  check_data_window(path, width, height, bytes_per_pixel,
                    header.compression() == Imf::DWAA_COMPRESSION || header.compression() == Imf::DWAB_COMPRESSION);

  const Imf::ChannelList& channels = header.channels();
  const auto has = [&](const std::string& name) { return channels.findChannel(name) != nullptr; };
  const auto has_triple = [&](const std::string& prefix) {
    return has(prefix + ".R") && has(prefix + ".G") && has(prefix + ".B");
  };

  // Layer names in stored order first, then any other "<prefix>.R/G/B" triples alphabetically.
  std::vector<std::string> names;
  const auto* order = header.findTypedAttribute<Imf::StringVectorAttribute>(layer_order_attribute);
  if (order)
    for (const std::string& name : order->value())
      if (!name.empty() && has_triple(name) && std::find(names.begin(), names.end(), name) == names.end())
        names.push_back(name);
  for (auto it = channels.begin(); it != channels.end(); ++it) {
    const std::string channel = it.name();
    if (channel.size() < 3 || channel.compare(channel.size() - 2, 2, ".R") != 0) continue;
    const std::string prefix = channel.substr(0, channel.size() - 2);
    if (has_triple(prefix) && std::find(names.begin(), names.end(), prefix) == names.end()) names.push_back(prefix);
  }
  // Our own files carry plain R, G, B as a copy of the first layer; skip that copy.
  const bool plain =
      has("R") && has("G") && has("B") && !order && std::find(names.begin(), names.end(), "rgb") == names.end();
  const bool luminance = names.empty() && !plain && has("Y");
  if (plain || luminance) names.insert(names.begin(), "rgb");
  if (names.empty()) throw InputError(path, "", "EXR file has no RGB or Y channels");

  Image image(static_cast<int>(width), static_cast<int>(height));
  for (const std::string& name : names) image.add_layer(name);
  Imf::FrameBuffer frame;  // built after all layers exist, so no pixel buffer moves under it
  for (size_t i = 0; i < names.size(); ++i) {
    const ImageLayer& layer = image.layers[i];
    const bool unnamed = i == 0 && (plain || luminance);
    for (int c = 0; c < (luminance && unnamed ? 1 : 3); ++c) {
      const std::string channel = luminance && unnamed ? "Y" : unnamed ? plain_rgb[c] : names[i] + rgb_suffixes[c];
      const Imf::Channel* info = channels.findChannel(channel);
      if (info->xSampling != 1 || info->ySampling != 1)
        throw InputError(path, "", "subsampled channel '" + channel + "' is not supported");
      insert_float_slice(frame, channel, layer, c, window);
    }
  }
  file.setFrameBuffer(frame);
  file.readPixels(window.min.y, window.max.y);
  if (luminance)
    for (Rgb& p : image.layers.front().pixels) p = Rgb(p.r);
  return image;
}

}  // namespace

Image read_exr(const std::string& path) {
  try {
    return read_exr_file(path);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path, "", std::string("cannot read EXR: ") + e.what());
  }
}

}  // namespace obscura
