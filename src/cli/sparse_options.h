// The --sparse flags of `render` and `bake` (8.3.1): registered once, the tolerances needing
// --sparse, applied over the scene file's settings only when given.
#pragma once

#include <CLI/CLI.hpp>

#include <optional>

#include "obscurance/sparse_grid.h"

namespace obscura::cli {

struct SparseOptions {
  bool sparse = false;
  std::optional<uint32_t> spacing, validation;
  std::optional<float> normal_tolerance, distance_tolerance, value_tolerance;

  // `grid` names what the quadtree runs over in the help ("pixels", "texels").
  void add_to(CLI::App& app, const std::string& grid);
  // With --sparse, `settings` (the scene file's, or the defaults) with the given tolerances over it.
  void apply(std::optional<SparseSettings>& settings) const;
};

}  // namespace obscura::cli
