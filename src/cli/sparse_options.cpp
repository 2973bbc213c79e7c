#include "cli/sparse_options.h"

#include "cli/number_options.h"

namespace obscura::cli {

void SparseOptions::add_to(CLI::App& app, const std::string& grid) {
  CLI::Option* on = app.add_flag("--sparse", sparse,
                                 "Sparse obscurances (8.3.1): W estimated on a quadtree of " + grid +
                                     " and interpolated where geometry and W agree; the error is measured and reported");
  const SparseSettings d;
  add_number(app, "--sparse-spacing", spacing,
                 "Coarsest quadtree cell in " + grid + ", a power of two (default " + std::to_string(d.spacing) + ")")
      ->needs(on);
  add_number(app, "--sparse-normal-tolerance", normal_tolerance,
                 "1 - cos of the normal angle an interpolated cell may span (default 0.03)")
      ->needs(on);
  add_number(app, "--sparse-distance-tolerance", distance_tolerance,
                 "Distance an interpolated cell's corners may span, as a fraction of dmax (default 0.3)")
      ->needs(on);
  add_number(app, "--sparse-value-tolerance", value_tolerance, "W difference an interpolated cell may span (default 0.1)")
      ->needs(on);
  add_number(app, "--sparse-validation", validation,
                 "Interpolated " + grid + " also estimated to measure the error (default " +
                     std::to_string(d.validation) + ")")
      ->needs(on);
}

void SparseOptions::apply(std::optional<SparseSettings>& settings) const {
  if (!sparse) return;
  if (!settings) settings.emplace();
  if (spacing) settings->spacing = *spacing;
  if (validation) settings->validation = *validation;
  if (normal_tolerance) settings->normal_tolerance = *normal_tolerance;
  if (distance_tolerance) settings->distance_tolerance = *distance_tolerance;
  if (value_tolerance) settings->value_tolerance = *value_tolerance;
}

}  // namespace obscura::cli
