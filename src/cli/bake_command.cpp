// obscura bake SCENE: obscurances per vertex, per patch or per lightmap texel, written for games
// (glb, PLY, EXR/PNG lightmaps) and for analysis (CSV, JSON summary).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "bake/bake_checkpoint.h"
#include "bake/bake_export.h"
#include "bake/bake_job.h"
#include "bake/bake_preview.h"
#include "bake/sparse_atlas_bake.h"
#include "cli/commands.h"
#include "cli/estimator_options.h"
#include "cli/format.h"
#include "cli/progress_bar.h"
#include "cli/scene_setup.h"
#include "cli/sparse_options.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_values.h"
#include "image/image_io.h"

namespace obscura::cli {

namespace {

struct BakeOptions {
  std::string scene;
  std::string target = "vertex";
  std::vector<std::string> outputs;
  uint32_t rays = 64;
  std::optional<float> patch_size, texels_per_unit;
  std::optional<int> resolution;
  int padding = 2;
  std::string uv_set = "auto";
  std::vector<std::string> objects;
  bool ao = false;
  int png_depth = 8;
  std::string preview, stats_json, checkpoint;
  bool resume = false, progress = false;
  double checkpoint_interval = 30;
  uint32_t invalid_probe_rays = 16;
  bool adaptive = false;
  std::optional<float> target_error;
  std::optional<uint32_t> max_rays;
  std::optional<uint32_t> threads;
  EstimatorOptions estimator;
  SparseOptions sparse;
};

constexpr const char* kBakeSampler = "sobol";

std::string extension_of(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// Every output is checked before the bake starts, so a long bake never fails at the end over a name.
void check_outputs(const std::vector<std::string>& outputs, BakeTarget target) {
  for (const std::string& out : outputs) {
    const std::string ext = extension_of(out);
    const bool per_vertex = target != BakeTarget::Atlas;
    if (ext == ".csv" || ext == ".ply") {
      if (!per_vertex)
        throw InputError(out, "", ext + " holds per-vertex or per-patch values; an atlas goes to .exr, .png or .glb");
    } else if (ext == ".exr" || ext == ".png") {
      if (per_vertex) throw InputError(out, "", "lightmap images need --target atlas (use .glb, .ply or .csv)");
    } else if (ext != ".glb" && ext != ".json") {
      throw InputError(out, "", "unknown output format (use .glb, .ply, .csv, .exr, .png or .json)");
    }
    const std::filesystem::path dir = std::filesystem::path(out).parent_path();
    std::error_code ec;
    if (!dir.empty() && !std::filesystem::is_directory(dir, ec)) throw InputError(out, "", "directory does not exist");
  }
}

int run_bake_command(const BakeOptions& o) {
  LoadedScene loaded = load_for_command(o.scene);
  ObscuranceSettings& obscurance = loaded.obscurance;
  RenderSettings& render = loaded.render;
  // Bakes cast 64-1024 rays per element, where the Owen-scrambled Sobol' nets give a lower error
  // than Halton at the same rays (bench/RESULTS.md, issue 3); renders' few rays per hit favour
  // Halton. The default unless the command line or the scene's render settings name a sampler.
  const bool scene_names_sampler = loaded.scene.settings.contains("render") && loaded.scene.settings["render"].contains("sampler");
  if (!scene_names_sampler) render.sampler = kBakeSampler;
  o.estimator.apply(obscurance, render);
  if (o.threads) render.threads = *o.threads;
  validate(obscurance);
  validate(render);

  BakeSettings bake;
  bake.target = parse_bake_target(o.target, "--target");
  bake.rays = o.rays;
  bake.ao = o.ao;
  bake.objects = o.objects;
  bake.invalid_probe_rays = o.invalid_probe_rays;
  if (o.adaptive) bake.target_error = *o.target_error;  // CLI11 makes --adaptive need it
  if (o.max_rays) bake.max_rays = *o.max_rays;
  o.sparse.apply(bake.sparse);
  bake.atlas.padding = o.padding;
  bake.atlas.uv_set = o.uv_set;
  if (o.texels_per_unit && o.resolution)
    throw InputError("", "--resolution", "give either --resolution or --texels-per-unit, not both");
  if (o.texels_per_unit) bake.atlas.texels_per_unit = *o.texels_per_unit;
  else bake.atlas.resolution = o.resolution ? *o.resolution : 1024;
  const float extent = max_component(loaded.scene.bounds().diagonal());
  bake.patch_size = o.patch_size ? *o.patch_size : (extent > 0 ? extent / 32 : 1.0f);
  validate(bake);
  if (o.png_depth != 8 && o.png_depth != 16) throw InputError("", "--png-depth", "must be 8 or 16");
  if (o.outputs.empty() && o.preview.empty() && o.stats_json.empty())
    throw InputError("", "-o", "nothing to write: give an output (-o bake.glb, .ply, .csv, .exr, .png, .json)");
  check_outputs(o.outputs, bake.target);
  if (o.resume && o.checkpoint.empty()) throw InputError("", "--resume", "needs --checkpoint FILE");
  if (bake.sparse && !o.checkpoint.empty())
    throw InputError("", "--checkpoint", "a --sparse bake is one pass over the whole atlas and cannot be checkpointed");

  EmbreeDevice device(render.threads);
  const RayScene scene(device, loaded.scene);
  Warnings warnings;
  const BakeElements elements = make_bake_elements(loaded.scene, bake, warnings);
  for (const std::string& line : warnings.summary())
    std::fprintf(stderr, "obscura: warning: %s: %s\n", loaded.scene.source.c_str(), line.c_str());
  const Baker baker(scene, elements, bake, obscurance, render);

  nlohmann::json obscurance_json = to_json(obscurance);
  obscurance_json.erase("rays");  // render's rays per hit; a bake's are settings.bake.rays
  const nlohmann::json settings = {{"bake", to_json(bake)},
                                   {"obscurance", obscurance_json},
                                   {"sampler", render.sampler},
                                   {"seed", render.seed},
                                   {"dmax", baker.dmax()}};
  BakeJobOptions job;
  job.threads = render.threads;
  job.checkpoint = o.checkpoint;
  job.resume = o.resume;
  job.checkpoint_interval = o.checkpoint_interval;
  job.fingerprint = bake_fingerprint(loaded.scene, settings, elements);
  std::error_code no_file;
  if (o.resume && !std::filesystem::exists(o.checkpoint, no_file))  // the first run of a restartable job
    std::fprintf(stderr, "obscura: no checkpoint %s yet: baking from scratch\n", o.checkpoint.c_str());

  Progress progress;
  cancel_on_interrupt(progress);
  BakeValues values;
  BakeRunStats stats;
  SparseStats sparse;
  std::vector<uint8_t> sparse_kind;  // per element, with --sparse
  uint64_t sparse_probe_rays = 0;
  try {
    ProgressBar bar(progress, std::string("bake ") + bake_target_name(bake.target), o.progress);
    if (bake.sparse) {
      const SparseBakeResult r =
          run_sparse_atlas_bake(baker, elements, *bake.sparse, render.seed, render.threads, values, &progress);
      stats = r.run;
      sparse = r.sparse;
      sparse_kind = r.kind;
      sparse_probe_rays = r.probe_rays;
    } else {
      stats = run_bake(baker, values, job, &progress);
    }
  } catch (const Cancelled&) {
    if (!o.checkpoint.empty())
      std::fprintf(stderr, "obscura: checkpoint saved to %s; add --resume to continue\n", o.checkpoint.c_str());
    throw;
  }

  size_t invalid = 0;
  for (uint8_t v : values.valid) invalid += v ? 0 : 1;
  if (bake.target == BakeTarget::Atlas) invalid -= std::min(invalid, elements.unusable);
  const double mrays = stats.seconds > 0 ? stats.rays / stats.seconds / 1e6 : 0;
  const AmbientTerm& ambient = baker.ambient();

  // Outputs: meshes and lightmaps are built once, whatever the number of files.
  std::optional<Image> lightmap;
  if (bake.target == BakeTarget::Atlas) lightmap = lightmap_image(elements, values, bake.atlas.padding);
  if (lightmap && bake.sparse) {  // EXR layer: texels estimated (1, 3) or interpolated (2)
    ImageLayer& kind = lightmap->add_layer("sparse");
    for (size_t i = 0; i < elements.texels.size(); ++i)
      kind.pixels[size_t(elements.texels[i].y) * lightmap->width + elements.texels[i].x] = Rgb(float(sparse_kind[i]));
  }
  std::optional<std::vector<BakedMesh>> meshes;
  const auto get_meshes = [&]() -> const std::vector<BakedMesh>& {
    if (!meshes) meshes = baked_meshes(loaded.scene, elements, values);
    return *meshes;
  };
  nlohmann::json summary = {
      {"scene", loaded.scene.source},
      {"target", bake_target_name(bake.target)},
      {"elements", elements.elements.size()},
      {"invalid_elements", invalid},
      {"resumed_elements", stats.resumed_elements},
      {"rays", stats.rays},
      {"seconds", stats.seconds},
      {"cpu_seconds", stats.cpu_seconds},
      {"build_seconds", scene.build_seconds()},
      {"mrays_per_s", mrays},
      {"triangles", loaded.scene.triangle_count()},
      {"dmax", baker.dmax()},
      {"Rave", to_json_array(ambient.average_reflectivity)},
      {"IA", to_json_array(ambient.ambient_intensity)},
      {"outputs", o.outputs},
      {"settings", settings}};
  if (bake.target_error) {
    // Rays per element, all kinds (W, plus AO and the atlas probe when they are on).
    std::vector<uint32_t> sorted = values.rays;
    std::sort(sorted.begin(), sorted.end());
    const auto quantile = [&](double q) { return sorted.empty() ? 0u : sorted[size_t(q * (sorted.size() - 1))]; };
    double mean = 0;
    for (uint32_t r : sorted) mean += r;
    mean = sorted.empty() ? 0 : mean / sorted.size();
    summary["adaptive"] = {{"target_error", *bake.target_error}, {"batch_rays", bake.rays},
                           {"max_rays", bake.max_rays},          {"mean_rays", mean},
                           {"p10_rays", quantile(0.1)},          {"p50_rays", quantile(0.5)},
                           {"p90_rays", quantile(0.9)},          {"max_used", quantile(1.0)}};
    std::fprintf(stderr, "obscura: adaptive: target error %g, rays per element: mean %.1f, p10 %u, median %u, p90 %u, max %u\n",
                 *bake.target_error, mean, quantile(0.1), quantile(0.5), quantile(0.9), quantile(1.0));
  }
  if (bake.sparse) {
    // The dense bake casts the same probe, and `rays` for W at every usable texel (an upper
    // bound: the estimator skips directions below the surface).
    const uint64_t dense_rays =
        sparse_probe_rays + uint64_t(elements.elements.size() - elements.unusable) * bake.rays;
    summary["sparse"] = sparse.to_json();
    summary["sparse"]["dense_rays"] = dense_rays;
    std::fprintf(stderr,
                 "obscura: sparse: %s of %s valid texels estimated (+%u validation), %s interpolated; rays %s against "
                 "%s dense (%.1f %%); interpolation RMSE %.4f +- %.4f (W, interpolated texels)\n",
                 format_count(sparse.estimated).c_str(), format_count(sparse.points).c_str(), sparse.validation,
                 format_count(sparse.interpolated).c_str(), format_count(stats.rays).c_str(),
                 format_count(dense_rays).c_str(), dense_rays ? 100.0 * stats.rays / dense_rays : 0.0, sparse.rmse,
                 sparse.rmse_stderr);
  }
  if (lightmap)
    summary["atlas"] = {{"width", elements.atlas.width},
                        {"height", elements.atlas.height},
                        {"charts", elements.atlas.chart_count},
                        {"texels_per_unit", elements.atlas.texels_per_unit},
                        {"generated", elements.atlas.generated},
                        {"texels", elements.texels.size()}};
  for (const std::string& out : o.outputs) {
    const std::string ext = extension_of(out);
    if (ext == ".csv") write_bake_csv(out, elements, values);
    else if (ext == ".ply") write_bake_ply(out, get_meshes());
    else if (ext == ".exr") write_exr(out, *lightmap);
    else if (ext == ".png")
      write_png(out, *lightmap, "obscurance", o.png_depth == 16 ? PngEncoding::Linear16 : PngEncoding::Srgb8);
    else if (ext == ".json") write_file_atomically(out, summary.dump(2) + "\n");
    else if (ext == ".glb") {
      const BakeNormalisation normalisation{obscurance.color_bleeding, ambient.average_reflectivity,
                                            ambient.ambient_intensity};
      std::optional<GlbLightmap> maps;
      if (lightmap) maps = glb_lightmap(*lightmap, normalisation, out);
      write_bake_glb(out, loaded.scene, get_meshes(), maps ? &*maps : nullptr, normalisation);
    }
  }
  if (!o.preview.empty()) {
    const Image preview = render_bake_preview(scene, loaded.camera, render.width, render.height, elements, values,
                                              lightmap ? &*lightmap : nullptr, render.threads);
    write_png(o.preview, preview, "obscurance");
  }
  if (!o.stats_json.empty()) write_file_atomically(o.stats_json, summary.dump(2) + "\n");
  if (!o.checkpoint.empty()) {
    std::error_code ec;
    std::filesystem::remove(o.checkpoint, ec);  // the outputs hold everything it had
  }

  std::fprintf(stderr,
               "obscura: bake %s: %s elements, %u rays each: %.3f s (+%.3f s BVH build), %s rays, %.2f Mrays/s; "
               "dmax %g, Rave (%.3f, %.3f, %.3f), IA (%.3f, %.3f, %.3f)\n",
               bake_target_name(bake.target), format_count(elements.elements.size()).c_str(), bake.rays,
               stats.seconds, scene.build_seconds(), format_count(stats.rays).c_str(), mrays, baker.dmax(),
               ambient.average_reflectivity.r, ambient.average_reflectivity.g, ambient.average_reflectivity.b,
               ambient.ambient_intensity.r, ambient.ambient_intensity.g, ambient.ambient_intensity.b);
  if (stats.resumed_elements)
    std::fprintf(stderr, "obscura: %s elements came from the checkpoint\n", format_count(stats.resumed_elements).c_str());
  if (lightmap)
    std::fprintf(stderr, "obscura: atlas %dx%d, %u charts (%s), %.4g texels per unit, %s texels, %zu invalid (filled)\n",
                 elements.atlas.width, elements.atlas.height, elements.atlas.chart_count,
                 elements.atlas.generated ? "generated" : "mesh UVs", elements.atlas.texels_per_unit,
                 format_count(elements.texels.size()).c_str(), invalid);
  return 0;
}

}  // namespace

Command add_bake_command(CLI::App& app) {
  auto o = std::make_shared<BakeOptions>();
  CLI::App* c = app.add_subcommand("bake", "Bake obscurance maps: per vertex, per patch or into a lightmap atlas");
  c->add_option("scene", o->scene, "Scene: builtin:NAME, a .json scene, or a mesh file (.obj .ply .gltf .glb)")
      ->required();
  c->add_option("--target", o->target, "vertex (default), patch or atlas")
      ->check(CLI::IsMember({"vertex", "patch", "atlas"}));
  c->add_option("-o,--output", o->outputs,
                "Output(s) by extension: .glb, .ply, .csv (vertex/patch), .exr, .png (atlas), .json (summary)");
  c->add_option("--rays", o->rays, "Obscurance rays per element (default 64; patches: the mean, by area)");
  c->add_option("--patch-size", o->patch_size, "Largest patch edge in world units (default: 1/32 of the scene)");
  c->add_option("--texels-per-unit", o->texels_per_unit, "Atlas texel density (instead of --resolution)");
  c->add_option("--resolution", o->resolution, "Atlas size in texels, square (default 1024)");
  c->add_option("--padding", o->padding, "Texels between charts, dilated into after the bake (default 2)");
  c->add_option("--uv-set", o->uv_set, "Lightmap UVs: auto (default: the meshes' second UV set, else generated), 0, 1")
      ->check(CLI::IsMember({"auto", "0", "1"}));
  c->add_option("--objects", o->objects, "Bake only these objects (names, comma-separated); the rest still occlude")
      ->delimiter(',');
  c->add_flag("--ao", o->ao, "Also bake ambient occlusion (step rho, no colour, distance dmax)");
  c->add_option("--invalid-probe-rays", o->invalid_probe_rays,
                "Atlas: rays per texel that find texels inside geometry (default 16; 0: none, all valid)");
  CLI::Option* adaptive = c->add_flag(
      "--adaptive", o->adaptive,
      "Adaptive: batches of --rays until W's standard error is below --target-error (vertex, atlas; 8.3.1)");
  CLI::Option* target = c->add_option("--target-error", o->target_error, "Standard error of W to stop at (with --adaptive)");
  CLI::Option* max_rays = c->add_option("--max-rays", o->max_rays, "Most rays per element with --adaptive (default 1024)");
  adaptive->needs(target);
  target->needs(adaptive);
  max_rays->needs(adaptive);
  o->sparse.add_to(*c, "texels");
  c->add_option("--png-depth", o->png_depth, "PNG lightmaps: 8 (sRGB, default) or 16 (linear)");
  c->add_option("--preview", o->preview, "Render the baked result from the scene camera to this PNG");
  c->add_option("--stats-json", o->stats_json, "Write the summary (elements, rays, seconds, Rave, IA, settings)");
  c->add_option("--checkpoint", o->checkpoint, "Save finished work to this file while baking (removed when done)");
  c->add_flag("--resume", o->resume,
              "Continue from --checkpoint (from scratch when there is none yet); the result equals an uninterrupted bake");
  c->add_option("--checkpoint-interval", o->checkpoint_interval, "Seconds between checkpoint saves (default 30)");
  c->add_option("--threads", o->threads, "Worker threads (default: all cores)");
  c->add_flag("--progress", o->progress, "Draw the progress bar even when stderr is not a terminal");
  o->estimator.add_to(*c, kBakeSampler);
  return [o] { return run_bake_command(*o); };
}

}  // namespace obscura::cli
