#include "cli/render_options.h"

#include <algorithm>
#include <cmath>

#include "cli/format.h"
#include "cli/number_options.h"
#include "core/error.h"
#include "core/file_extension.h"
#include "render/integrator.h"

namespace obscura::cli {

void RenderOptions::add_to(CLI::App& c) {
  c.add_option("--integrator", integrator, "What to render (default " + RenderSettings{}.integrator + ")")
      ->check(CLI::IsMember(integrator_names()));
  add_number(c, "--spp", spp, "Primary samples per pixel (default 8)");
  add_number(c, "--obs-rays", obs_rays, "Obscurance rays per hit (default 5; ao: rays per sample, default 1)");
  add_number(c, "--threads", threads, "Worker threads (default: all cores)");
  add_number(c, "--width", width, "Image width (default 800)");
  add_number(c, "--height", height, "Image height (default 600)");
  add_number(c, "--max-depth", max_depth, "Specular recursion depth (default 6) / path tracer's path length cap");
  add_number(c, "--ao-distance", ao_distance, "ao integrator's maxdistance (default 0: dmax)");
  add_number(c, "--exposure", exposure,
             "PNG exposure in stops, " + std::to_string(-kMaxExposure) + " to " + std::to_string(kMaxExposure) +
                 " (default 0)");
  c.add_option("--png-aov", png_aov,
               "AOV written to PNG outputs (default final; the obscurance integrator's: " +
                   join(integrator_aov_names(RenderSettings{}.integrator)) + ")");
  c.add_flag("--progress", progress, "Draw the progress bar even when stderr is not a terminal");
  CLI::Option* adaptive_flag =
      c.add_flag("--adaptive", adaptive, "Adaptive obscurances: batches of --obs-rays until the standard error of W "
                                         "is below --target-error (section 8.3.1)");
  CLI::Option* target = add_number(c, "--target-error", target_error, "Standard error of W to stop at (with --adaptive)");
  CLI::Option* max = add_number(c, "--max-rays", max_rays, "Most obscurance rays per hit with --adaptive (default 256)");
  adaptive_flag->needs(target);
  target->needs(adaptive_flag);
  max->needs(adaptive_flag);
  sparse.add_to(c, "pixels");
  estimator.add_to(c);
}

void RenderOptions::apply(LoadedScene& loaded) const {
  RenderSettings& render = loaded.render;
  ObscuranceSettings& obscurance = loaded.obscurance;
  estimator.apply(obscurance, render);
  if (integrator) render.integrator = *integrator;
  if (spp) render.spp = *spp;
  if (obs_rays) obscurance.rays = *obs_rays;
  else if (render.integrator == "ao" && !(loaded.scene.settings.contains("obscurance") &&
                                           loaded.scene.settings["obscurance"].contains("rays")))
    obscurance.rays = 1;  // pbrt's default; a mesh file's own obscurance block holds only its ambient term
  if (threads) render.threads = *threads;
  if (width) render.width = *width;
  if (height) render.height = *height;
  if (max_depth) render.max_depth = *max_depth, render.max_path_length = *max_depth;
  if (ao_distance) render.ao_distance = *ao_distance;
  if (adaptive) obscurance.target_error = *target_error;  // CLI11 makes --adaptive need it
  if (max_rays) obscurance.max_rays = *max_rays;
  if (obscurance.target_error && render.integrator != "obscurance")
    throw InputError("", "--adaptive", "adaptive sampling is for the obscurance integrator, not " + render.integrator);
  sparse.apply(obscurance.sparse);
  if (obscurance.sparse && render.integrator != "obscurance")
    throw InputError("", "--sparse", "sparse sampling is for the obscurance integrator, not " + render.integrator);
  validate(render);
  validate(obscurance);
  print_warnings(estimator.warnings());
  if (!(std::abs(exposure) <= kMaxExposure))
    throw InputError("", "--exposure", "must be between -" + std::to_string(kMaxExposure) + " and " +
                                           std::to_string(kMaxExposure) + " stops");
  const std::vector<std::string> aovs = integrator_aov_names(render.integrator);
  if (std::find(aovs.begin(), aovs.end(), png_aov) == aovs.end()) {
    std::string names;
    for (const std::string& a : aovs) names += (names.empty() ? "" : ", ") + a;
    throw InputError("", "--png-aov", "the " + render.integrator + " integrator has no AOV '" + png_aov +
                                          "' (it has " + names + ")");
  }
}

bool is_png(const std::string& path) { return lower_extension(path) == ".png"; }

void check_image_format(const std::string& path) {
  if (!is_png(path) && lower_extension(path) != ".exr") throw InputError(path, "", "unknown image format (use .png or .exr)");
}

}  // namespace obscura::cli
