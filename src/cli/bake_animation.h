// The animated half of `obscura bake`: --animate over a frame range, and --frame N of an animated
// scene (vertex and patch targets), both through bake/animation_bake.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "bake/bake_scene.h"
#include "cli/scene_setup.h"

namespace obscura::cli {

struct AnimatedBakeOptions {
  std::vector<std::string> outputs;  // --animate: .csv/.ply as numbered patterns, one .glb, one .json
  std::string preview;               // --animate: a numbered .png pattern or an .mp4
  std::string stats_json;
  std::string frames;                // --frames
  std::optional<int> single_frame;   // --frame N: that frame alone, outputs named as given
  bool progress = false;
  bool quiet_frames = false;         // no line per frame
};

// `loaded` is the scene at rest (with its animation); `request` the resolved bake settings.
int run_animated_bake(const LoadedScene& loaded, const BakeRequest& request, const AnimatedBakeOptions& o);

}  // namespace obscura::cli
