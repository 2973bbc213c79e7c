#include "cli/estimator_options.h"

#include <cmath>
#include <sstream>
#include <vector>

#include "cli/format.h"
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
  app.add_option("--dmax", dmax, "Maximum obscurance distance (default: 0.4 x the scene's largest extent)");
  app.add_option("--rho", rho, "Falloff rho(d): " + join(falloff_names()) + " (default " + d.rho + "; step is ambient occlusion)")
      ->check(CLI::IsMember(falloff_names()));
  app.add_option("--color-bleeding", color_bleeding, "Colour bleeding, eq. 4.1: on (default) or off")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--sampler", sampler, "Point set: " + join(sampler_names()) + " (default " + default_sampler + ")")
      ->check(CLI::IsMember(sampler_names()));
  app.add_option("--seed", seed, "Random seed (default 0); the same seed gives the same result on any thread count");
  app.add_option("--ambient-intensity", ambient_intensity, "Override IA (r,g,b radiance), eq. 3.3/4.2");
  app.add_option("--average-reflectivity", average_reflectivity, "Override Rave (r,g,b), eq. 3.4");
  app.add_option("--nondiffuse", nondiffuse,
                 "Obscurance rays meeting mirrors/glass (6.2.2): " + join(nondiffuse_policy_names()) + " (default " +
                     d.nondiffuse + ")")
      ->check(CLI::IsMember(nondiffuse_policy_names()));
  app.add_option("--translucent-occluder", translucent_occluder,
                 "R(Q) of a translucent occluder as a fraction of Rave, 0 (black) to 1 (Rave); default 0.5")
      ->check(CLI::Range(0.0f, 1.0f));
  app.add_option("--ambient", ambient, "Ambient term (4.6): " + join(ambient_mode_names()) + " (default " + d.ambient + ")")
      ->check(CLI::IsMember(ambient_mode_names()));
  app.add_option("--lightshot-paths", lightshot_paths, "Light paths shot for --ambient lightshot / --expand-direct (default 100000)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--expand-direct", expand_direct,
               "Important secondary reflectors (4.4): virtual point lights from light-shot first hits add the first bounce; IA keeps the later ones");
  app.add_option("--vpls", vpls, "Virtual point lights for --expand-direct (default 256)")->check(CLI::PositiveNumber);
  app.add_option("--vpl-samples", vpl_samples, "VPLs visited per shading point, an unbiased systematic subset (default 32; 0 = all)");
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
  if (expand_direct) obscurance.expand_direct = true;
  if (vpls) obscurance.vpls = *vpls;
  if (vpl_samples) obscurance.vpl_samples = *vpl_samples;
}

}  // namespace obscura::cli
