// OpenEXR reading and writing. OpenEXR reports every problem by throwing std::exception subclasses;
// they are converted to InputError naming the file.
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringVectorAttribute.h>

#include <algorithm>
#include <set>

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

Image read_exr_file(const std::string& path) {
  Imf::InputFile file(path.c_str());
  const Imf::Header& header = file.header();
  const Imath::Box2i window = header.dataWindow();
  const int64_t width = int64_t(window.max.x) - window.min.x + 1;
  const int64_t height = int64_t(window.max.y) - window.min.y + 1;
  if (width <= 0 || height <= 0 || width * height > max_exr_pixels)
    throw InputError(path, "", "EXR data window is empty or too large");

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
