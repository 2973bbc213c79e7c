#include "cli/estimator_options.h"

#include <cmath>
#include <sstream>
#include <vector>

#include "cli/format.h"
#include "cli/number_options.h"
#include "core/error.h"
#include "obscurance/falloff.h"
#include "obscurance/nondiffuse.h"
#include "sampling/sampler.h"

namespace obscura::cli {

namespace {

std::vector<float> parse_numbers(const std::string& text, const std::string& option) {
  std::vector<float> values;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      const float v = std::stof(item, &used);
      if (used != item.size() || !std::isfinite(v)) throw std::invalid_argument(item);
      values.push_back(v);
    } catch (const std::exception&) {
      throw InputError("", option, "'" + text + "' is not a comma-separated list of numbers");
    }
  }
  return values;
}

}  // namespace

Rgb parse_rgb(const std::string& text, const std::string& option) {
  const auto v = parse_numbers(text, option);
  if (v.size() == 1) return Rgb(v[0]);
  if (v.size() != 3) throw InputError("", option, "expected r,g,b or one number");
  return {v[0], v[1], v[2]};
}

Vec3 parse_vec3(const std::string& text, const std::string& option) {
  const auto v = parse_numbers(text, option);
  if (v.size() != 3) throw InputError("", option, "expected x,y,z");
  return {v[0], v[1], v[2]};
}

void EstimatorOptions::add_to(CLI::App& app, const std::string& default_sampler) {
  const ObscuranceSettings d;
  add_number(app, "--dmax", dmax, "Maximum obscurance distance (default: 0.4 x the scene's largest extent)");
  app.add_option("--rho", rho, "Falloff rho(d): " + join(falloff_names()) + " (default " + d.rho + "; step is ambient occlusion)")
      ->check(CLI::IsMember(falloff_names()));
  app.add_option("--color-bleeding", color_bleeding, "Colour bleeding, eq. 4.1: on (default) or off")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--sampler", sampler, "Point set: " + join(sampler_names()) + " (default " + default_sampler + ")")
      ->check(CLI::IsMember(sampler_names()));
  add_number(app, "--seed", seed, "Random seed (default 0); the same seed gives the same result on any thread count");
  app.add_option("--ambient-intensity", ambient_intensity, "Override IA (r,g,b radiance, >= 0), eq. 3.3/4.2")
      ->check(number_list({1, 3}, "r,g,b or one number"));
  app.add_option("--average-reflectivity", average_reflectivity, "Override Rave (r,g,b, >= 0; above 1 warns), eq. 3.4")
      ->check(number_list({1, 3}, "r,g,b or one number"));
  app.add_option("--nondiffuse", nondiffuse,
                 "Obscurance rays meeting mirrors/glass (6.2.2): " + join(nondiffuse_policy_names()) + " (default " +
                     d.nondiffuse + ")")
      ->check(CLI::IsMember(nondiffuse_policy_names()));
  add_number(app, "--translucent-occluder", translucent_occluder,
             "R(Q) of a translucent occluder as a fraction of Rave, 0 (black) to 1 (Rave); default 0.5");
  app.add_option("--ambient", ambient,
                 "Ambient term (4.6, 8.3.2): " + join(ambient_mode_names()) + " (default " + d.ambient +
                     "; lightshot: one IA measured from light paths; local: IA per region and orientation)")
      ->check(CLI::IsMember(ambient_mode_names()));
  add_number(app, "--ambient-cells", ambient_cells,
             "--ambient local: grid cells along the scene's largest extent, 1 to " + std::to_string(kMaxAmbientCells) +
                 " (default " + std::to_string(d.ambient_cells) + ")");
  add_number(app, "--lightshot-paths", lightshot_paths,
             "Light paths shot for --ambient lightshot/local and --expand-direct (default: as many as --lightshot-error asks)");
  add_number(app, "--lightshot-error", lightshot_error,
             "Relative standard error of the light-shot IA (and of the local cells' light) the path count aims at (default " +
                 format_number(d.lightshot_error) + ")");
  app.add_flag("--expand-direct", expand_direct,
               "Important secondary reflectors (4.4): virtual point lights from light-shot first hits add the first bounce; IA keeps the later ones");
  add_number(app, "--vpls", vpls, "Virtual point lights for --expand-direct (default " + std::to_string(d.vpls) + ")");
  add_number(app, "--vpl-samples", vpl_samples,
             "VPLs visited per shading point, an unbiased systematic subset (default " + std::to_string(d.vpl_samples) +
                 "; 0 = all)");
}

void EstimatorOptions::apply(ObscuranceSettings& obscurance, RenderSettings& render) const {
  if (dmax) obscurance.dmax = *dmax;
  if (rho) obscurance.rho = *rho;
  if (color_bleeding) obscurance.color_bleeding = *color_bleeding == "on";
  if (sampler) render.sampler = *sampler;
  if (seed) render.seed = *seed;
  if (ambient_intensity) obscurance.ambient_intensity = parse_rgb(*ambient_intensity, "--ambient-intensity");
  if (average_reflectivity) obscurance.average_reflectivity = parse_rgb(*average_reflectivity, "--average-reflectivity");
  if (nondiffuse) obscurance.nondiffuse = *nondiffuse;
  if (translucent_occluder) obscurance.translucent_occluder = *translucent_occluder;
  if (ambient) obscurance.ambient = *ambient;
  if (lightshot_paths) obscurance.lightshot_paths = *lightshot_paths;
  if (lightshot_error) obscurance.lightshot_error = *lightshot_error;
  if (ambient_cells) obscurance.ambient_cells = *ambient_cells;
  if (expand_direct) obscurance.expand_direct = true;
  if (vpls) obscurance.vpls = *vpls;
  if (vpl_samples) obscurance.vpl_samples = *vpl_samples;
}

std::vector<std::string> EstimatorOptions::warnings() const {
  ObscuranceSettings given;  // only what the command line gave, so a scene file's values are not blamed on it
  if (average_reflectivity) given.average_reflectivity = parse_rgb(*average_reflectivity, "--average-reflectivity");
  return doubtful_settings(given);
}

}  // namespace obscura::cli
