// obscura diff A B: per-layer MSE, RMSE and mean relative error of A against reference B.
#include <cstdio>

#include "cli/commands.h"
#include "core/error.h"
#include "image/image_diff.h"
#include "image/image_io.h"

#include <nlohmann/json.hpp>

namespace obscura::cli {

namespace {

struct DiffOptions {
  std::string a, b;
  bool json = false;
};

int run_diff(const DiffOptions& o) {
  const Image a = read_image(o.a), b = read_image(o.b);
  const std::vector<LayerDiff> diffs = diff_images(a, b);
  if (diffs.empty()) {
    std::string names_a, names_b;
    for (const ImageLayer& l : a.layers) names_a += (names_a.empty() ? "" : ", ") + l.name;
    for (const ImageLayer& l : b.layers) names_b += (names_b.empty() ? "" : ", ") + l.name;
    throw InputError(o.a, "", "no layer in common with " + o.b + " (" + o.a + " has " + names_a + "; " + o.b +
                                  " has " + names_b + ")");
  }
  if (o.json) {
    nlohmann::json out = nlohmann::json::array();
    for (const LayerDiff& d : diffs)
      out.push_back({{"layer", d.layer}, {"mse", d.mse}, {"rmse", d.rmse},
                     {"mean_relative_error", d.mean_relative_error}, {"pixels", d.pixels},
                     {"nonfinite", d.nonfinite}});
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  std::printf("%-14s %14s %14s %14s\n", "layer", "MSE", "RMSE", "mean rel err");
  for (const LayerDiff& d : diffs)
    std::printf("%-14s %14.6g %14.6g %14.6g%s\n", d.layer.c_str(), d.mse, d.rmse, d.mean_relative_error,
                d.nonfinite ? "  (non-finite pixels skipped)" : "");
  return 0;
}

}  // namespace

Command add_diff_command(CLI::App& app) {
  auto o = std::make_shared<DiffOptions>();
  CLI::App* c = app.add_subcommand("diff", "Compare two images (PNG or EXR, per AOV layer); B is the reference");
  c->add_option("a", o->a, "Image to judge")->required();
  c->add_option("b", o->b, "Reference image")->required();
  c->add_flag("--json", o->json, "Print JSON instead of a table");
  return [o] { return run_diff(*o); };
}

}  // namespace obscura::cli
