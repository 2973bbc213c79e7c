// Internal to the bake layer: charts for a generated lightmap atlas, and their packing.
#pragma once

#include <cstdint>
#include <vector>

#include "core/vec.h"
#include "core/warnings.h"
#include "scene/scene.h"

namespace obscura::atlas {

// Triangles whose geometric normals stay within this cone of the chart's seed normal share a chart.
inline constexpr float kChartConeDegrees = 45.0f;

// A set of edge-connected triangles of one object, flattened without overlaps. `uvs` are in world
// units, three per triangle (in the order of `triangles`), inside [0, width] x [0, height] with
// width >= height.
struct Chart {
  uint32_t object = 0;
  std::vector<uint32_t> triangles;
  std::vector<Vec2> uvs;
  float width = 0, height = 0;
};

// Charts of every object, in a deterministic order (object, then first triangle). Triangles of
// zero area get no chart; their count is returned in `zero_area` (the caller warns).
std::vector<Chart> make_charts(const Scene& scene, size_t& zero_area);

// Where a chart's box goes: its top-left texel and its size in texels.
struct ChartPlacement {
  int x = 0, y = 0, width = 0, height = 0;
};

// A chart's box in texels at density `texels_per_unit`: the chart plus a margin, snapped to whole
// texels so that the chart lies strictly inside it.
int chart_box_size(float extent, float texels_per_unit);

// First-fit shelf packing of the charts' boxes into a square of `resolution` texels, `padding`
// texels between boxes and along the border. `order` is the charts sorted tallest first (see
// packing_order). Returns false (placements unspecified) when they do not fit.
bool pack_charts(const std::vector<Chart>& charts, const std::vector<uint32_t>& order, float texels_per_unit,
                 int resolution, int padding, std::vector<ChartPlacement>& placements);
std::vector<uint32_t> packing_order(const std::vector<Chart>& charts);

// The largest density at which the charts fit into `resolution`; throws InputError when they do not
// fit even at one texel each. `source` names the scene in messages.
float fit_density(const std::vector<Chart>& charts, int resolution, int padding, const std::string& source,
                  std::vector<ChartPlacement>& placements);
// The smallest square (up to 16384) that holds the charts at `texels_per_unit`; throws InputError
// when none does.
int fit_resolution(const std::vector<Chart>& charts, float texels_per_unit, int padding, const std::string& source,
                   std::vector<ChartPlacement>& placements);

inline constexpr int kMaxResolution = 16384;

}  // namespace obscura::atlas
