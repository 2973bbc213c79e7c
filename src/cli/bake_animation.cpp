// `obscura bake SCENE --animate` (every frame, incrementally) and `bake SCENE --frame N` of an
// animated scene (one frame, through the same code, so the two agree byte for byte): per-frame
// CSV and PLY files, one .glb that plays the frames, a preview video, and a report per frame.
#include "cli/bake_animation.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <optional>

#include "bake/animation_bake.h"
#include "bake/bake_exporters.h"
#include "bake/bake_preview.h"
#include "cli/ffmpeg_video.h"
#include "cli/format.h"
#include "cli/frame_pattern.h"
#include "cli/frame_range.h"
#include "cli/progress_bar.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file_extension.h"
#include "image/image_io.h"
#include "scene/scene_at_frame.h"

namespace obscura::cli {

namespace {

// The exported meshes' places and the vertices whose W changed since the first frame.
std::vector<GlbMeshFrame> glb_frame(const std::vector<BakedMesh>& first, const std::vector<BakedMesh>& now,
                                    const std::vector<Transform>& motion) {
  std::vector<GlbMeshFrame> out;
  for (size_t m = 0; m < now.size(); ++m) {
    if (now[m].indices.empty()) continue;
    GlbMeshFrame f;
    f.motion = motion[m];
    for (size_t v = 0; v < now[m].obscurance.size(); ++v) {
      const Rgb a = first[m].obscurance[v], b = now[m].obscurance[v];
      if (a.r != b.r || a.g != b.g || a.b != b.b) {
        f.vertices.push_back(uint32_t(v));
        f.obscurance.push_back(b);
      }
    }
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace

int run_animated_bake(const LoadedScene& loaded, const BakeRequest& request, const AnimatedBakeOptions& o) {
  const Scene& scene = loaded.scene;
  if (!scene.animation) throw InputError(scene.source, "", "has no animation to bake (--animate)");
  const Animation& animation = *scene.animation;
  const FrameRange range = o.single_frame ? FrameRange{*o.single_frame, *o.single_frame}
                                          : parse_frame_range(o.frames, animation);
  if (o.single_frame) (void)scene_at_frame(scene, *o.single_frame);  // its error for a frame out of range
  const BakeSettings& bake = request.bake;
  if (bake.target == BakeTarget::Atlas)
    throw InputError("", "--target", "animated bakes are per vertex or per patch (an atlas is one lightmap per frame: "
                                     "bake it with --frame N)");

  // Outputs: per-frame files (numbered patterns with --animate, the names given with --frame),
  // one .glb, one .json.
  struct PerFrame {
    std::string name;
    std::optional<FramePattern> pattern;
    std::string path(int frame) const { return pattern ? pattern->path(frame) : name; }
  };
  std::vector<PerFrame> per_frame;
  std::vector<std::string> glbs, jsons;
  for (const std::string& out : o.outputs) {
    const BakeExporter& e = bake_exporter_for(out, bake.target);
    const std::string ext = e.extension;
    if (ext == ".json") jsons.push_back(out);
    else if (ext == ".glb" && !o.single_frame) glbs.push_back(out);
    else per_frame.push_back({out, o.single_frame ? std::nullopt : std::optional<FramePattern>(FramePattern(out, "-o"))});
  }
  std::optional<PerFrame> preview;
  std::string video;
  if (!o.preview.empty()) {
    if (!o.single_frame && lower_extension(o.preview) == ".mp4") {
      video = o.preview;
      check_ffmpeg(video);
      check_writable(video);
      const std::filesystem::path v(video);
      const std::filesystem::path dir = v.parent_path() / (v.stem().string() + "_frames");
      std::error_code ec;
      std::filesystem::create_directories(dir, ec);
      if (ec) throw SystemError(dir.string() + ": cannot create the preview's frame directory: " + ec.message());
      preview = PerFrame{"", FramePattern((dir / "frame_####.png").string(), "--preview")};
    } else {
      if (lower_extension(o.preview) != ".png") throw InputError(o.preview, "", "the preview is a PNG image (or, with --animate, an .mp4 video)");
      preview = PerFrame{o.preview, o.single_frame ? std::nullopt : std::optional<FramePattern>(FramePattern(o.preview, "--preview"))};
    }
  }
  for (const PerFrame& f : per_frame) check_writable(f.path(range.first));
  if (preview) check_writable(preview->path(range.first));
  for (const std::string& f : glbs) check_writable(f);
  for (const std::string& f : jsons) check_writable(f);
  if (!o.stats_json.empty()) check_writable(o.stats_json);

  EmbreeDevice device(request.render.threads);
  AmbientTerm ambient;
  const ObscuranceSettings obscurance =
      frozen_ambient_settings(device, scene, request.obscurance, request.render, &ambient);
  ambient.source = request.obscurance.ambient_intensity ? AmbientSource::kOverride : ambient.source;

  Progress progress;
  cancel_on_interrupt(progress);
  nlohmann::json frames = nlohmann::json::array();
  std::vector<BakedMesh> first_meshes;
  GlbAnimation glb_animation;
  glb_animation.fps = animation.fps;
  std::vector<Transform> first_motion;
  double seconds = 0;
  uint64_t rays = 0;
  size_t elements = 0;
  float dmax = 0;
  const nlohmann::json no_summary = nlohmann::json::object();
  {
    ProgressBar bar(progress, "bake --animate", o.progress);
    bake_animation(device, scene, range.first, range.last, bake, obscurance, request.render,
                   [&](const AnimationBakeFrame& f) {
      const BakeOutput output{.scene = f.posed,
                              .elements = f.bake.elements(),
                              .values = f.bake.values(),
                              .bake = bake,
                              .obscurance = obscurance,
                              .ambient = ambient,
                              .lightmap = nullptr,
                              .summary = no_summary,
                              .png_depth = 8};
      for (const PerFrame& p : per_frame) bake_exporter_for(p.name, bake.target).write(p.path(f.frame), output);
      if (preview) {
        const Camera camera = f.posed.camera ? *f.posed.camera : loaded.camera;
        const Image image = render_bake_preview(f.bake.ray_scene(), camera, request.render.width, request.render.height,
                                                f.bake.elements(), f.bake.values(), nullptr, request.render.threads);
        write_png(preview->path(f.frame), image, "obscurance");
      }
      if (!glbs.empty()) {
        // Each mesh's motion since the first frame, for the .glb's node animation.
        std::vector<Transform> motion;
        for (size_t obj = 0; obj < scene.objects.size(); ++obj)
          if (f.bake.elements().baked_object[obj]) motion.push_back(animation.object_motion(obj, f.frame));
        if (f.frame == range.first) {
          first_meshes = output.meshes();
          first_motion = motion;
        } else {
          for (size_t m = 0; m < motion.size(); ++m) motion[m] = motion[m] * first_motion[m].inverse();
          glb_animation.frames.push_back(glb_frame(first_meshes, output.meshes(), motion));
        }
      }
      elements = f.bake.elements().elements.size();
      dmax = f.bake.dmax();
      seconds += f.seconds;
      rays += f.rays;
      frames.push_back({{"frame", f.frame},
                        {"recomputed", f.update.recomputed.size()},
                        {"changed", f.update.changed.size()},
                        {"rays", f.rays},
                        {"seconds", f.seconds}});
      if (!o.single_frame) {
        if (!o.quiet_frames)
          std::fprintf(stderr, "%sobscura: frame %d: %s of %s elements recomputed (%s changed), %s rays, %.3f s\n",
                       o.progress || ::isatty(STDERR_FILENO) ? "\r\033[2K" : "", f.frame, format_count(f.update.recomputed.size()).c_str(),
                       format_count(f.bake.elements().elements.size()).c_str(),
                       format_count(f.update.changed.size()).c_str(), format_count(f.rays).c_str(), f.seconds);
      }
    }, &progress);
  }
  const nlohmann::json summary = {
      {"scene", scene.source},
      {"target", bake_target_name(bake.target)},
      {"frames", {range.first, range.last}},
      {"fps", animation.fps},
      {"elements", elements},
      {"dmax", dmax},
      {"Rave", {ambient.average_reflectivity.r, ambient.average_reflectivity.g, ambient.average_reflectivity.b}},
      {"IA", {ambient.ambient_intensity.r, ambient.ambient_intensity.g, ambient.ambient_intensity.b}},
      {"IA_source", ambient_source_name(ambient.source)},
      {"ambient_frozen_at_frame", animation.first_frame},
      {"seconds", seconds},
      {"rays", rays},
      {"per_frame", frames},
      {"outputs", o.outputs},
      {"settings", {{"bake", to_json(bake)}, {"obscurance", to_json(obscurance)}, {"sampler", request.render.sampler},
                    {"seed", request.render.seed}}}};
  for (const std::string& f : jsons) write_file_atomically(f, summary.dump(2) + "\n");
  if (!o.stats_json.empty()) write_file_atomically(o.stats_json, summary.dump(2) + "\n");
  for (const std::string& f : glbs) {
    const BakeNormalisation normalisation{obscurance.color_bleeding, ambient.average_reflectivity,
                                          ambient.ambient_intensity};
    write_bake_glb(f, scene, first_meshes, nullptr, normalisation, &glb_animation);
  }
  if (!video.empty()) {
    encode_video(preview->pattern->ffmpeg_pattern(), range.first, range.count(), animation.fps, video);
    std::fprintf(stderr, "obscura: wrote %s (%d frames at %g fps)\n", video.c_str(), range.count(), animation.fps);
  }
  uint64_t recomputed = 0;
  for (const nlohmann::json& f : frames) recomputed += f["recomputed"].get<uint64_t>();
  std::fprintf(stderr,
               "obscura: bake %s, frames %d..%d: %s elements, %s recomputed in all (%.1f %% of a bake per frame after "
               "the first), %s rays, %.3f s; dmax %g, Rave (%.3f, %.3f, %.3f), IA (%.3f, %.3f, %.3f) frozen at frame %d\n",
               bake_target_name(bake.target), range.first, range.last, format_count(elements).c_str(),
               format_count(recomputed).c_str(),
               range.count() > 1 && elements
                   ? 100.0 * double(recomputed - std::min<uint64_t>(recomputed, elements)) / double(elements) / (range.count() - 1)
                   : 100.0,
               format_count(rays).c_str(), seconds, dmax, ambient.average_reflectivity.r, ambient.average_reflectivity.g,
               ambient.average_reflectivity.b, ambient.ambient_intensity.r, ambient.ambient_intensity.g,
               ambient.ambient_intensity.b, animation.first_frame);
  return 0;
}

}  // namespace obscura::cli
