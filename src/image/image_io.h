// Reading and writing Images as PNG (display-encoded, one layer) and OpenEXR (float, all layers).
// Every writer goes through a temporary file and a rename, so a failed write leaves no output.
// Every reader reports a bad or truncated file as InputError naming the file; none may crash.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "image/image.h"
#include "image/texture.h"
#include "image/tone_map.h"

namespace obscura {

// How a PNG's samples encode the layer's linear values.
enum class PngEncoding {
  Srgb8,     // 8-bit, sRGB transfer (display images, colour textures)
  Linear8,   // 8-bit, values as they are (data such as glTF occlusion maps)
  Linear16,  // 16-bit, values as they are, tagged gamma 1.0 (lightmaps without banding)
};

// The PNG file's bytes: for embedding (glTF buffers). Throws InputError (naming `what`) as
// write_png does.
std::vector<uint8_t> encode_png(const Image& image, const std::string& layer, PngEncoding encoding,
                                const std::string& what, const ToneMap& tone = {});

// A colour texture as an 8-bit PNG: sRGB colour, plus its alpha channel (linear coverage) when
// it has one, row 0 at the top. For embedding a scene's textures (glTF base colour images).
std::vector<uint8_t> encode_texture_png(const Texture& texture, const std::string& what);

// Writes encode_png's bytes through a temporary file and a rename.
void write_png(const std::string& path, const Image& image, const std::string& layer, PngEncoding encoding,
               const ToneMap& tone = {});

// 8-bit RGB sRGB PNG of the named layer, after exposure. Throws InputError if the layer is missing,
// the image is empty, or the file cannot be written.
void write_png(const std::string& path, const Image& image, const std::string& layer, const ToneMap& tone = {});

// 32-bit float, ZIP-compressed EXR. The first layer is also written as plain "R", "G", "B" (what
// viewers show by default), and every layer, the first included, as "<name>.R/G/B" so tools see
// named AOVs. The layer order is stored in a string-vector attribute "obscuraLayers".
void write_exr(const std::string& path, const Image& image);

// Chooses the format by extension (.png writes the first layer, .exr writes all; case-insensitive).
void write_image(const std::string& path, const Image& image, const ToneMap& tone = {});

// PNG (8 or 16 bit, grey or RGB, alpha dropped; treated as sRGB whatever its bit depth, like
// textures) -> one linear layer "rgb".
Image read_png(const std::string& path);
// EXR: every "<layer>.R/G/B" triple becomes a layer, in the stored order when the file has one.
// Plain R, G, B become a layer "rgb" placed first, unless the file is one of ours (then they are a
// copy of the first layer) or already has a layer named "rgb". A luminance-only file (Y) becomes
// a grey "rgb" layer.
Image read_exr(const std::string& path);
// Chooses the reader from the file's signature, not its name.
Image read_image(const std::string& path);

}  // namespace obscura
