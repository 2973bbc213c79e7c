// The lightmap layout of a bake: where every triangle corner of the scene lands in one shared
// texture, taken from the meshes' own lightmap UVs or generated as non-overlapping padded charts,
// and which texels stand for which surface points.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/rgb.h"
#include "core/vec.h"
#include "core/warnings.h"
#include "scene/scene.h"

namespace obscura {

struct AtlasOptions {
  float texels_per_unit = 0;    // world-space texel density; 0: derived from `resolution`
  int resolution = 0;           // square atlas size in texels; 0: derived from `texels_per_unit`
  int padding = 2;              // texels kept free between charts, and dilated into after the bake
  std::string uv_set = "auto";  // auto: the meshes' lightmap UVs when every object has them,
                                // otherwise generated charts; "0" / "1": that UV set (error if absent)
};

// uv in [0,1]^2 with v up (v = 0 is the bottom row of the image), as texture lookups elsewhere.
struct LightmapAtlas {
  int width = 0, height = 0;
  std::vector<std::vector<Vec2>> corner_uvs;  // [object][3 * triangle + corner]
  uint32_t chart_count = 0;
  // [object][triangle]: the chart (uv island) it lies in, 0 .. chart_count - 1, so that texels of
  // different charts, neighbours in the atlas but not on the surface, are told apart.
  std::vector<std::vector<uint32_t>> triangle_chart;
  float texels_per_unit = 0;  // the density achieved (texels per world unit), for the summary
  bool generated = false;     // charts made here (false: the meshes' own UVs)
};

// Throws InputError naming the option when neither or both of texels_per_unit and resolution are
// set, when the requested UV set is missing, or when the atlas would exceed 16384^2 texels.
// Zero-area charts and UV-less objects under "auto" are handled with one summarised warning.
LightmapAtlas build_atlas(const Scene& scene, const AtlasOptions& options, Warnings& warnings);

// A texel to bake and the surface point it stands for.
struct LightmapTexel {
  uint32_t x = 0, y = 0;            // pixel, row 0 at the top
  uint32_t object = 0, triangle = 0;
  float b1 = 0, b2 = 0;             // barycentrics: p = (1 - b1 - b2) p0 + b1 p1 + b2 p2
  bool centre_covered = false;      // false: the centre lies outside every triangle; the point is
                                    // the nearest one on a triangle touching the texel
};

// Conservative rasterisation: every texel whose square a triangle touches, once, in row-major
// order. A texel whose centre some triangle covers takes that triangle; otherwise the triangle
// nearest to its centre (in texels), at the nearest point.
std::vector<LightmapTexel> rasterize_atlas(const Scene& scene, const LightmapAtlas& atlas);

// Texel states for fill_and_dilate.
enum class TexelState : uint8_t { Empty, Valid, Invalid };

// Replaces every Invalid texel with the mean of its valid neighbours (8-connected, repeated
// outwards until each is filled; a chart with no valid texel stays as it is), then extends the
// charts `padding` texels into Empty texels the same way, so bilinear filtering at chart borders
// reads baked values. Each channel vector has width * height entries; states are updated
// (filled texels become Valid).
void fill_and_dilate(std::vector<std::vector<float>*> channels, std::vector<TexelState>& state, int width,
                     int height, int padding);

}  // namespace obscura
