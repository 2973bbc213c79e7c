// obscura render SCENE: renders with one integrator and writes PNG/EXR, stats line and JSON.
#include <cstdio>
#include <filesystem>
#include <optional>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "cli/commands.h"
#include "cli/format.h"
#include "cli/progress_bar.h"
#include "cli/render_options.h"
#include "cli/scene_setup.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_values.h"
#include "image/image_io.h"
#include "render/integrator.h"
#include "render/render_job.h"

#include <algorithm>
#include <cmath>

namespace obscura::cli {

namespace {

struct RenderCommandOptions {
  std::string scene;
  std::optional<int> frame;
  std::vector<std::string> outputs;
  std::string stats_json;
  RenderOptions render;
};

constexpr const char* kDefaultOutput = "render.png";

int run_render(const RenderCommandOptions& o) {
  LoadedScene loaded = load_for_command(o.scene, o.frame);
  o.render.apply(loaded);
  const RenderSettings& render = loaded.render;
  const ObscuranceSettings& obscurance = loaded.obscurance;
  const std::vector<std::string> outputs = o.outputs.empty() ? std::vector<std::string>{kDefaultOutput} : o.outputs;
  for (const std::string& out : outputs) check_image_format(out);

  // Every file is checked before the render starts, so a long render never fails at the end.
  for (const std::string& out : outputs) check_writable(out);
  if (!o.stats_json.empty()) check_writable(o.stats_json);

  EmbreeDevice device(render.threads);
  const RayScene scene(device, loaded.scene);
  Progress progress;
  cancel_on_interrupt(progress);
  RenderResult result;
  {
    ProgressBar bar(progress, "render", o.render.progress);
    result = render_image(scene, loaded.camera, render, obscurance, &progress);
  }
  for (const std::string& out : outputs) {
    if (is_png(out)) write_png(out, result.image, o.render.png_aov, ToneMap{o.render.exposure});
    else write_image(out, result.image, ToneMap{o.render.exposure});
  }
  const AmbientTerm analytic = resolve_ambient(loaded.scene, obscurance);
  const float dmax = obscurance.dmax ? *obscurance.dmax : default_dmax(loaded.scene);
  const double mrays = result.rays.total() / result.seconds / 1e6;
  std::fprintf(stderr,
               "obscura: %s %ux%u, %u spp%s: %.3f s (+%.3f s BVH build), %s rays (camera %s, "
               "shadow %s, obscurance %s, specular %s, bounce %s), %.2f Mrays/s\n",
               render.integrator.c_str(), render.width, render.height, render.spp,
               integrator_casts_obscurance_rays(render.integrator)
                   ? (", " + std::to_string(obscurance.rays) + " obscurance rays").c_str()
                   : "",
               result.seconds,
               scene.build_seconds(), format_count(result.rays.total()).c_str(),
               format_count(result.rays.camera).c_str(), format_count(result.rays.shadow).c_str(),
               format_count(result.rays.obscurance).c_str(), format_count(result.rays.specular).c_str(),
               format_count(result.rays.bounce).c_str(), mrays);
  if (result.ambient_field && result.lightshot) {
    const AmbientField& f = *result.ambient_field;
    const Rgb ia = f.global(), se = f.global_error();
    std::fprintf(stderr,
                 "obscura: ambient %s: %u light paths, IA (%.4f %.4f %.4f) +- (%.4f %.4f %.4f)%s, %.3f s\n",
                 obscurance.ambient.c_str(), result.lightshot->paths, ia.r, ia.g, ia.b, se.r, se.g, se.b,
                 result.ambient_source == AmbientSource::kLocal
                     ? (", local " + format_number(f.range().p05) + " .. " + format_number(f.range().p95) + " (5-95 %)").c_str()
                     : "",
                 result.ambient_seconds);
  }
  if (obscurance.target_error && render.integrator == "obscurance") {
    const nlohmann::json a = result.rays.adaptive_json(obscurance.rays);
    std::fprintf(stderr,
                 "obscura: adaptive: %s estimates, target error %g, obscurance rays per estimate: mean %.1f, "
                 "p10 %u, median %u, p90 %u, p99 %u, max %u (cap %u)\n",
                 format_count(a["estimates"].get<uint64_t>()).c_str(), *obscurance.target_error,
                 a["mean_rays"].get<double>(), a["p10_rays"].get<uint32_t>(), a["p50_rays"].get<uint32_t>(),
                 a["p90_rays"].get<uint32_t>(), a["p99_rays"].get<uint32_t>(), a["max_rays"].get<uint32_t>(),
                 obscurance.max_rays / obscurance.rays * obscurance.rays);
  }
  nlohmann::json sparse_json;
  if (result.sparse) {
    // What the dense render would cast: the render pass's own obscurance rays (the cache pass's
    // stand for samples that then look the cache up), plus obs-rays for every first-hit W that
    // came from the cache (an upper bound: the estimator skips directions below the surface).
    const SparseStats& sp = *result.sparse;
    const uint64_t dense_rays = result.rays.obscurance - sp.rays + result.rays.sparse_lookups * obscurance.rays;
    sparse_json = sp.to_json();
    sparse_json["seconds"] = result.sparse_seconds;
    sparse_json["lookups"] = result.rays.sparse_lookups;
    sparse_json["obscurance_rays"] = result.rays.obscurance;
    sparse_json["dense_obscurance_rays"] = dense_rays;
    sparse_json["settings"] = to_json(*obscurance.sparse);
    std::fprintf(stderr,
                 "obscura: sparse: %s of %s hit pixels estimated (+%u validation), %s interpolated; %s first-hit W "
                 "from the cache; obscurance rays %s against %s dense (%.1f %%), cache pass %.3f s; interpolation "
                 "RMSE %.4f +- %.4f (obscurance AOV, interpolated pixels)\n",
                 format_count(sp.estimated).c_str(), format_count(sp.points).c_str(), sp.validation,
                 format_count(sp.interpolated).c_str(), format_count(result.rays.sparse_lookups).c_str(),
                 format_count(result.rays.obscurance).c_str(), format_count(dense_rays).c_str(),
                 dense_rays ? 100.0 * result.rays.obscurance / dense_rays : 0.0, result.sparse_seconds, sp.rmse,
                 sp.rmse_stderr);
  }
  if (result.dropped_samples)
    std::fprintf(stderr, "obscura: warning: %llu samples were NaN or infinite and were left out\n",
                 static_cast<unsigned long long>(result.dropped_samples));
  if (!o.stats_json.empty()) {
    nlohmann::json stats = {
        {"scene", loaded.scene.source},
        {"seconds", result.seconds},
        {"build_seconds", scene.build_seconds()},
        {"rays", result.rays.to_json()},
        {"mrays_per_s", mrays},
        {"triangles", loaded.scene.triangle_count()},
        {"dmax", dmax},
        {"Rave", to_json_array(result.average_reflectivity)},
        {"IA", to_json_array(result.ambient_intensity)},
        {"ambient", obscurance.ambient},
        {"analytic", {{"Rave", to_json_array(analytic.average_reflectivity)},
                      {"IA", to_json_array(analytic.ambient_intensity)}, {"total_area", analytic.total_area}}},
        {"dropped_samples", result.dropped_samples},
        {"outputs", outputs},
        {"settings", {{"render", to_json(render)}, {"obscurance", to_json(obscurance)}}}};
    if (result.lightshot) stats["lightshot"] = to_json(*result.lightshot);
    stats["IA_source"] = ambient_source_name(result.ambient_source);
    if (result.ambient_field) {
      stats["ambient_field"] = result.ambient_field->to_json();
      stats["ambient_seconds"] = result.ambient_seconds;
    }
    if (obscurance.target_error) stats["adaptive"] = result.rays.adaptive_json(obscurance.rays);
    if (result.sparse) stats["sparse"] = sparse_json;
    write_file_atomically(o.stats_json, stats.dump(2) + "\n");
  }
  if (o.outputs.empty())
    std::fprintf(stderr, "obscura: wrote %s (no -o given)\n", std::filesystem::absolute(kDefaultOutput).c_str());
  return 0;
}

}  // namespace

Command add_render_command(CLI::App& app) {
  auto o = std::make_shared<RenderCommandOptions>();
  CLI::App* c = app.add_subcommand("render", "Render a scene (obscurances, path tracing or ambient occlusion)");
  c->add_option("scene", o->scene, "Scene: builtin:NAME, a .json scene, or a mesh file (.obj .ply .gltf .glb)")
      ->required();
  add_frame_option(*c, o->frame);
  c->add_option("-o,--output", o->outputs, "Output image(s): .png (tone-mapped final) and/or .exr (all AOVs)");
  c->add_option("--stats-json", o->stats_json, "Write timing and ray counts as JSON");
  o->render.add_to(*c);
  return [o] { return run_render(*o); };
}

}  // namespace obscura::cli
