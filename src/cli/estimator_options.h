// Command-line options shared by every command that estimates obscurances (render, probe, and
// later bake): registered once, applied over the scene file's settings only when given.
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "core/vec.h"
#include "render/settings.h"

namespace obscura::cli {

struct EstimatorOptions {
  std::optional<float> dmax;
  std::optional<std::string> rho, color_bleeding, sampler, ambient_intensity, average_reflectivity;
  std::optional<uint64_t> seed;
  std::optional<std::string> nondiffuse;
  std::optional<float> translucent_occluder;
  std::optional<std::string> ambient;
  std::optional<uint32_t> lightshot_paths, vpls, vpl_samples, ambient_cells;
  std::optional<float> lightshot_error;
  bool expand_direct = false;

  // `default_sampler` only names the default in the help text (the command sets the value).
  void add_to(CLI::App& app, const std::string& default_sampler = RenderSettings{}.sampler);
  // Overrides the fields of `obscurance` / `render` that were given on the command line.
  void apply(ObscuranceSettings& obscurance, RenderSettings& render) const;
  // doubtful_settings() of the values given on the command line (Rave above 1), for warnings.
  std::vector<std::string> warnings() const;
};

// "r,g,b" or a single number; throws InputError naming `option`.
Rgb parse_rgb(const std::string& text, const std::string& option);
Vec3 parse_vec3(const std::string& text, const std::string& option);

}  // namespace obscura::cli
