// obscura bake SCENE: obscurances per vertex, per patch or per lightmap texel, written for games
// (glb, PLY, EXR/PNG lightmaps) and for analysis (CSV, JSON summary).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "bake/bake_exporters.h"
#include "cli/bake_animation.h"
#include "scene/scene_at_frame.h"
#include "bake/bake_preview.h"
#include "bake/bake_scene.h"
#include "bake/bake_summary.h"
#include "cli/commands.h"
#include "cli/estimator_options.h"
#include "cli/format.h"
#include "cli/number_options.h"
#include "cli/progress_bar.h"
#include "cli/scene_setup.h"
#include "cli/sparse_options.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "image/image_io.h"

namespace obscura::cli {

namespace {

struct BakeOptions {
  std::string scene;
  std::optional<int> frame;
  bool animate = false;
  std::string frames;
  std::string target = bake_target_name(BakeSettings{}.target);
  std::vector<std::string> outputs;
  uint32_t rays = BakeSettings{}.rays;
  std::optional<float> patch_size, texels_per_unit;
  std::optional<int> resolution;  // neither it nor texels_per_unit: kDefaultAtlasResolution
  int padding = 2;
  std::string uv_set = "auto";
  std::vector<std::string> objects;
  bool ao = false;
  int png_depth = 8;
  std::string preview, stats_json, checkpoint;
  bool resume = false, progress = false;
  double checkpoint_interval = 30;
  uint32_t invalid_probe_rays = BakeSettings{}.invalid_probe_rays;
  bool adaptive = false;
  std::optional<float> target_error;
  std::optional<uint32_t> max_rays;
  std::optional<uint32_t> threads;
  EstimatorOptions estimator;
  SparseOptions sparse;
};

// The BakeSettings the options ask for; the scene fills in what they leave (resolve_bake_defaults).
BakeSettings bake_settings(const BakeOptions& o) {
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
  // BakeSettings reads 0 as "the default" for these three: a 0 given here is refused, not replaced.
  if (o.patch_size && *o.patch_size == 0) throw InputError("", "--patch-size", "must be a positive length");
  if (o.texels_per_unit && *o.texels_per_unit == 0) throw InputError("", "--texels-per-unit", "must be a positive number");
  if (o.resolution && *o.resolution == 0) throw InputError("", "--resolution", "must be between 1 and 16384");
  if (o.texels_per_unit) bake.atlas.texels_per_unit = *o.texels_per_unit;
  if (o.resolution) bake.atlas.resolution = *o.resolution;
  if (o.patch_size) bake.patch_size = *o.patch_size;
  return bake;
}

// ".glb (vertex, patch, atlas), .ply (vertex, patch), ..." from the exporter table.
std::string output_formats_help() {
  std::string help;
  for (const BakeExporter& e : bake_exporters()) {
    std::vector<std::string> targets;
    for (const std::string& t : bake_target_names())
      if (parse_bake_target(t, "") == BakeTarget::Atlas ? e.atlas : e.per_element) targets.push_back(t);
    help += (help.empty() ? "" : ", ") + std::string(e.extension) + " (" + join(targets) + ")";
  }
  return help;
}

// Every output is checked before the bake starts, so a long bake never fails at the end over a name.
void check_outputs(const BakeOptions& o, BakeTarget target) {
  if (o.png_depth != 8 && o.png_depth != 16) throw InputError("", "--png-depth", "must be 8 or 16");
  if (o.outputs.empty() && o.preview.empty() && o.stats_json.empty())
    throw InputError("", "-o", "nothing to write: give an output (-o bake.glb, .ply, .csv, .exr, .png, .json)");
  for (const std::string& out : o.outputs) bake_exporter_for(out, target);
  if (!o.preview.empty() && lower_extension(o.preview) != ".png")
    throw InputError(o.preview, "", "the preview is a PNG image: name it .png");
  for (const std::string& out : o.outputs) check_writable(out);
  for (const std::string* file : {&o.preview, &o.stats_json, &o.checkpoint})
    if (!file->empty()) check_writable(*file);
}

void print_summary(const BakeResult& r, const BakeSettings& bake, double build_seconds) {
  const AmbientTerm& ambient = r.ambient;
  if (r.adaptive)
    std::fprintf(stderr, "obscura: adaptive: target error %g, rays per element: mean %.1f, p10 %u, median %u, p90 %u, max %u\n",
                 *bake.target_error, r.adaptive->mean, r.adaptive->p10, r.adaptive->p50, r.adaptive->p90,
                 r.adaptive->max);
  if (r.sparse) {
    const SparseStats& sp = *r.sparse;
    std::fprintf(stderr,
                 "obscura: sparse: %s of %s valid texels estimated (+%u validation), %s interpolated; rays %s against "
                 "%s dense (%.1f %%); interpolation RMSE %.4f +- %.4f (W, interpolated texels)\n",
                 format_count(sp.estimated).c_str(), format_count(sp.points).c_str(), sp.validation,
                 format_count(sp.interpolated).c_str(), format_count(r.stats.rays).c_str(),
                 format_count(r.sparse_dense_rays).c_str(),
                 r.sparse_dense_rays ? 100.0 * r.stats.rays / r.sparse_dense_rays : 0.0, sp.rmse, sp.rmse_stderr);
  }
  const double mrays = r.stats.seconds > 0 ? r.stats.rays / r.stats.seconds / 1e6 : 0;
  std::fprintf(stderr,
               "obscura: bake %s: %s elements, %u rays each: %.3f s (+%.3f s BVH build), %s rays, %.2f Mrays/s; "
               "dmax %g, Rave (%.3f, %.3f, %.3f), IA (%.3f, %.3f, %.3f)\n",
               bake_target_name(bake.target), format_count(r.elements.elements.size()).c_str(), bake.rays,
               r.stats.seconds, build_seconds, format_count(r.stats.rays).c_str(), mrays, r.dmax,
               ambient.average_reflectivity.r, ambient.average_reflectivity.g, ambient.average_reflectivity.b,
               ambient.ambient_intensity.r, ambient.ambient_intensity.g, ambient.ambient_intensity.b);
  if (r.ambient.source == AmbientSource::kLocal && !r.values.ambient.empty()) {
    Rgb lo(INFINITY), hi(0.0f);
    for (const Rgb& ia : r.values.ambient)
      for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], ia[c]), hi[c] = std::max(hi[c], ia[c]);
    std::fprintf(stderr, "obscura: local IA per element (ia_r/g/b beside W) from (%.3f, %.3f, %.3f) to (%.3f, %.3f, %.3f)\n",
                 lo.r, lo.g, lo.b, hi.r, hi.g, hi.b);
  }
  if (r.stats.resumed_elements)
    std::fprintf(stderr, "obscura: %s elements came from the checkpoint\n", format_count(r.stats.resumed_elements).c_str());
  if (r.lightmap) {
    const LightmapAtlas& atlas = r.elements.atlas;
    std::fprintf(stderr, "obscura: atlas %dx%d, %u charts (%s), %.4g texels per unit, %s texels, %zu invalid (filled)\n",
                 atlas.width, atlas.height, atlas.chart_count, atlas.generated ? "generated" : "mesh UVs",
                 atlas.texels_per_unit, format_count(r.elements.texels.size()).c_str(), r.invalid);
  }
}

int run_bake_command(const BakeOptions& o) {
  // An animated scene's frames bake through the moving-object bake (bake_animation.h), --frame N
  // too, so that it equals frame N of --animate; atlases bake the posed scene like a still.
  LoadedScene loaded = load_for_command(o.scene);
  const bool animated = o.animate || (o.frame && loaded.scene.animation &&
                                      parse_bake_target(o.target, "--target") != BakeTarget::Atlas);
  if (o.frame && !animated) {
    loaded.scene = scene_at_frame(loaded.scene, *o.frame);
    if (loaded.scene.camera) loaded.camera = *loaded.scene.camera;
  }
  BakeRequest request;
  request.obscurance = loaded.obscurance;
  request.render = loaded.render;
  use_bake_sampler_default(loaded.scene, request.render);
  o.estimator.apply(request.obscurance, request.render);
  if (o.threads) request.render.threads = *o.threads;
  validate(request.obscurance);
  validate(request.render);
  print_warnings(o.estimator.warnings());
  request.bake = bake_settings(o);
  resolve_bake_defaults(loaded.scene, request.bake);
  validate(request.bake);
  const BakeSettings& bake = request.bake;
  if (animated) {
    if (!o.checkpoint.empty())
      throw InputError("", "--checkpoint", "an animated bake has no checkpoint (each frame after the first takes a "
                                           "fraction of a bake; rerun it, or bake frames apart with --frame N)");
    if (o.outputs.empty() && o.preview.empty() && o.stats_json.empty())
      throw InputError("", "-o", "nothing to write: give an output (-o frames/bake_####.csv, _####.ply, bake.glb, .json)");
    if (o.png_depth != 8 && o.png_depth != 16) throw InputError("", "--png-depth", "must be 8 or 16");
    AnimatedBakeOptions a;
    a.outputs = o.outputs;
    a.preview = o.preview;
    a.stats_json = o.stats_json;
    a.frames = o.frames;
    a.single_frame = o.animate ? std::nullopt : o.frame;
    a.progress = o.progress;
    return run_animated_bake(loaded, request, a);
  }
  if (!o.frames.empty()) throw InputError("", "--frames", "is for --animate");
  check_outputs(o, bake.target);
  if (o.resume && o.checkpoint.empty()) throw InputError("", "--resume", "needs --checkpoint FILE");
  if (!(o.checkpoint_interval >= 0)) throw InputError("", "--checkpoint-interval", "must be a number of seconds >= 0");
  if (bake.sparse && !o.checkpoint.empty())
    throw InputError("", "--checkpoint", "a --sparse bake is one pass over the whole atlas and cannot be checkpointed");
  request.job.checkpoint = o.checkpoint;
  request.job.resume = o.resume;
  request.job.checkpoint_interval = o.checkpoint_interval;
  std::error_code no_file;
  if (o.resume && !std::filesystem::exists(o.checkpoint, no_file))  // the first run of a restartable job
    std::fprintf(stderr, "obscura: no checkpoint %s yet: baking from scratch\n", o.checkpoint.c_str());

  EmbreeDevice device(request.render.threads);
  const RayScene scene(device, loaded.scene);
  Warnings warnings;
  BakeElements elements = make_bake_elements(loaded.scene, bake, warnings);
  for (const std::string& line : warnings.summary())
    std::fprintf(stderr, "obscura: warning: %s: %s\n", loaded.scene.source.c_str(), line.c_str());
  Progress progress;
  cancel_on_interrupt(progress);
  BakeResult result;
  try {
    ProgressBar bar(progress, std::string("bake ") + bake_target_name(bake.target), o.progress);
    result = bake_scene(scene, request, std::move(elements), &progress);
  } catch (const Cancelled&) {
    if (!o.checkpoint.empty())
      std::fprintf(stderr, "obscura: checkpoint saved to %s; add --resume to continue\n", o.checkpoint.c_str());
    throw;
  }

  const nlohmann::json summary = bake_summary(result, loaded.scene, scene.build_seconds(), o.outputs);
  const BakeOutput output{.scene = loaded.scene,
                          .elements = result.elements,
                          .values = result.values,
                          .bake = bake,
                          .obscurance = request.obscurance,
                          .ambient = result.ambient,
                          .lightmap = result.lightmap ? &*result.lightmap : nullptr,
                          .summary = summary,
                          .png_depth = o.png_depth};
  for (const std::string& out : o.outputs) bake_exporter_for(out, bake.target).write(out, output);
  if (!o.preview.empty()) {
    const Image preview =
        render_bake_preview(scene, loaded.camera, request.render.width, request.render.height, result.elements,
                            result.values, result.lightmap ? &*result.lightmap : nullptr, request.render.threads);
    write_png(o.preview, preview, "obscurance");
  }
  if (!o.stats_json.empty()) write_file_atomically(o.stats_json, summary.dump(2) + "\n");
  if (!o.checkpoint.empty()) {
    std::error_code ec;
    std::filesystem::remove(o.checkpoint, ec);  // the outputs hold everything it had
  }
  print_summary(result, bake, scene.build_seconds());
  return 0;
}

}  // namespace

Command add_bake_command(CLI::App& app) {
  auto o = std::make_shared<BakeOptions>();
  CLI::App* c = app.add_subcommand("bake", "Bake obscurance maps: per vertex, per patch or into a lightmap atlas");
  c->add_option("scene", o->scene, "Scene: builtin:NAME, a .json scene, or a mesh file (.obj .ply .gltf .glb)")
      ->required();
  CLI::Option* frame = add_frame_option(*c, o->frame);
  CLI::Option* animate = c->add_flag(
      "--animate", o->animate,
      "Bake every frame of the scene's animation, updating only what the moving objects affect (vertex, patch)");
  c->add_option("--frames", o->frames, "With --animate: the frames, A:B (inclusive), A:, :B or N (default: all)")
      ->needs(animate);
  animate->excludes(frame);
  c->add_option("--target", o->target, "The elements that get a value (default " + o->target + ")")
      ->check(CLI::IsMember(bake_target_names()));
  c->add_option("-o,--output", o->outputs, "Output(s) by extension: " + output_formats_help());
  add_number(*c, "--rays", o->rays, "Obscurance rays per element (default " + std::to_string(o->rays) + "; patches: the mean, by area)");
  add_number(*c, "--patch-size", o->patch_size, "Largest patch edge in world units (default: 1/32 of the scene)");
  add_number(*c, "--texels-per-unit", o->texels_per_unit, "Atlas texel density (instead of --resolution)");
  add_number(*c, "--resolution", o->resolution, "Atlas size in texels, square, 1 to 16384 (default " + std::to_string(kDefaultAtlasResolution) + ")");
  add_number(*c, "--padding", o->padding, "Texels between charts, dilated into after the bake, 0 to 64 (default 2)");
  c->add_option("--uv-set", o->uv_set, "Lightmap UVs: auto (default: the meshes' second UV set, else generated), 0, 1")
      ->check(CLI::IsMember({"auto", "0", "1"}));
  c->add_option("--objects", o->objects, "Bake only these objects (names, comma-separated); the rest still occlude")
      ->delimiter(',');
  c->add_flag("--ao", o->ao, "Also bake ambient occlusion (step rho, no colour, distance dmax)");
  add_number(*c, "--invalid-probe-rays", o->invalid_probe_rays,
                "Atlas: rays per texel that find texels inside geometry (default " +
                    std::to_string(o->invalid_probe_rays) + "; 0: none, all valid)");
  CLI::Option* adaptive = c->add_flag(
      "--adaptive", o->adaptive,
      "Adaptive: batches of --rays until W's standard error is below --target-error (vertex, atlas; 8.3.1)");
  CLI::Option* target = add_number(*c, "--target-error", o->target_error, "Standard error of W to stop at (with --adaptive)");
  CLI::Option* max_rays = add_number(*c, "--max-rays", o->max_rays, "Most rays per element with --adaptive (default 1024)");
  adaptive->needs(target);
  target->needs(adaptive);
  max_rays->needs(adaptive);
  o->sparse.add_to(*c, "texels");
  add_number(*c, "--png-depth", o->png_depth, "PNG lightmaps: 8 (sRGB, default) or 16 (linear)");
  c->add_option("--preview", o->preview, "Render the baked result from the scene camera to this PNG");
  c->add_option("--stats-json", o->stats_json, "Write the summary (elements, rays, seconds, Rave, IA, settings)");
  c->add_option("--checkpoint", o->checkpoint, "Save finished work to this file while baking (removed when done)");
  c->add_flag("--resume", o->resume,
              "Continue from --checkpoint (from scratch when there is none yet); the result equals an uninterrupted bake");
  add_number(*c, "--checkpoint-interval", o->checkpoint_interval, "Seconds between checkpoint saves (default 30)");
  add_number(*c, "--threads", o->threads, "Worker threads (default: all cores)");
  c->add_flag("--progress", o->progress, "Draw the progress bar even when stderr is not a terminal");
  o->estimator.add_to(*c, kDefaultBakeSampler);
  return [o] { return run_bake_command(*o); };
}

}  // namespace obscura::cli
