// The options of `obscura render`, shared with `obscura animate` (which renders every frame with
// them): registered once, applied over the scene file's settings only when given.
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "cli/estimator_options.h"
#include "cli/scene_setup.h"
#include "cli/sparse_options.h"

namespace obscura::cli {

struct RenderOptions {
  std::optional<std::string> integrator;
  std::optional<uint32_t> spp, obs_rays, threads, width, height, max_depth;
  std::optional<float> ao_distance, target_error;
  std::optional<uint32_t> max_rays;
  bool adaptive = false;
  float exposure = 0;
  std::string png_aov = "final";
  bool progress = false;
  EstimatorOptions estimator;
  SparseOptions sparse;

  // Everything but the scene, the outputs and --stats-json, which each command words itself.
  void add_to(CLI::App& command);
  // Overrides the loaded scene's render and obscurance settings with the options given, and
  // checks them all (InputError naming the option or the scene file's key).
  void apply(LoadedScene& loaded) const;
};

// 2^64 already turns any radiance white; beyond 2^127 the scale itself is infinite.
constexpr int kMaxExposure = 64;

bool is_png(const std::string& path);
// Throws InputError naming `path` unless it is a .png or .exr.
void check_image_format(const std::string& path);

}  // namespace obscura::cli
