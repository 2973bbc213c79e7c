// obscura animate SCENE: renders an animated scene's frames with the full renderer (every option
// of `render`) to numbered PNG/EXR files and, for an .mp4 output, a video through ffmpeg.
// Restarting the same command skips the frames already written for the same scene and settings
// (a manifest beside the frames records what each was rendered from), so an interrupted or
// extended job resumes where it stopped.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>

#include <nlohmann/json.hpp>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "bake/bake_checkpoint.h"
#include "cli/commands.h"
#include "cli/ffmpeg_video.h"
#include "cli/format.h"
#include "cli/frame_pattern.h"
#include "cli/frame_range.h"
#include "cli/progress_bar.h"
#include "cli/render_options.h"
#include "cli/scene_setup.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file_extension.h"
#include "image/image_io.h"
#include "render/frame_renderer.h"
#include "render/render_job.h"
#include "scene/scene_at_frame.h"

namespace obscura::cli {

namespace {

struct AnimateOptions {
  std::string scene;
  std::vector<std::string> outputs;
  std::string frames;  // "A:B", "A:", ":B" or "N"; empty: the animation's range
  std::string stats_json;
  std::string reuse;  // empty: the integrator's default where it applies, else none
  uint32_t reuse_frames = 2;
  RenderOptions render;
};

constexpr const char* kDefaultOutput = "animation.mp4";

// What a frame's image depends on beyond the scene at that frame: the settings, the tone map
// and AOV of PNG outputs, the camera and the lights (bake_fingerprint counts lights only where
// they set Rave; a render's direct light always depends on them).
nlohmann::json frame_settings(const LoadedScene& loaded, const RenderOptions& o, const Scene& posed,
                              const Camera& camera, const std::string& reuse, uint32_t reuse_frames) {
  nlohmann::json lights = nlohmann::json::array();
  for (const PointLight& l : posed.point_lights)
    lights.push_back({l.position.x, l.position.y, l.position.z, l.intensity.r, l.intensity.g, l.intensity.b});
  for (const DirectionalLight& l : posed.directional_lights)
    lights.push_back({l.direction.x, l.direction.y, l.direction.z, l.irradiance.r, l.irradiance.g, l.irradiance.b});
  return {{"render", to_json(loaded.render)},
          {"obscurance", to_json(loaded.obscurance)},
          {"png", {{"exposure", o.exposure}, {"aov", o.png_aov}}},
          {"camera",
           {camera.position.x, camera.position.y, camera.position.z, camera.look_at.x, camera.look_at.y,
            camera.look_at.z, camera.up.x, camera.up.y, camera.up.z, camera.fov_degrees}},
          {"lights", lights},
          {"reuse", {reuse, reuse_frames}}};
}

std::string hex(uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

// Per output pattern, per frame: the digest of what the frame was rendered from. One file per
// directory prefix ("frames/shot_####.png" and "frames/shot_####.exr" share frames/shot_frames.json).
class FrameManifest {
 public:
  explicit FrameManifest(std::string path) : path_(std::move(path)) {
    std::error_code ec;
    if (!std::filesystem::exists(path_, ec)) return;
    try {
      std::ifstream in(path_);
      json_ = nlohmann::json::parse(in);
      if (!json_.is_object() || json_.value("version", 0) != 1 || !json_.contains("outputs") ||
          !json_["outputs"].is_object())
        throw std::runtime_error("not a frame manifest");
    } catch (const std::exception&) {
      // A damaged manifest only costs re-rendering: it vouches for no frame.
      json_ = nlohmann::json::object();
    }
  }
  // Patterns by their file name: the manifest sits in their directory, however it was typed.
  bool vouches(const FramePattern& p, int frame, const std::string& digest) const {
    const std::string pattern = std::filesystem::path(p.pattern()).filename().string();
    if (!json_.contains("outputs") || !json_["outputs"].contains(pattern)) return false;
    const nlohmann::json& frames = json_["outputs"][pattern];
    const std::string key = std::to_string(frame);
    return frames.is_object() && frames.contains(key) && frames[key] == digest;
  }
  void record(const FramePattern& p, int frame, const std::string& digest) {
    const std::string pattern = std::filesystem::path(p.pattern()).filename().string();
    json_["version"] = 1;
    json_["outputs"][pattern][std::to_string(frame)] = digest;
  }
  // After a frame's files are written, so the manifest never vouches for a file not yet there.
  void save() const { write_file_atomically(path_, json_.dump(1) + "\n"); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  nlohmann::json json_ = nlohmann::json::object();
};

// A rendered frame's line of --stats-json: time, rays by kind, the ambient term and what it reused.
nlohmann::json frame_json(int frame, const FrameRender& made, uint64_t pixels) {
  const RenderResult& r = made.result;
  const FrameReuseStats& u = made.reuse;
  uint64_t weighted = 0;
  for (size_t k = 0; k < u.reused_per_pixel_histogram.size(); ++k) weighted += k * u.reused_per_pixel_histogram[k];
  return {{"frame", frame},
          {"skipped", false},
          {"seconds", r.seconds},
          {"ambient_seconds", r.ambient_seconds},
          {"rays", r.rays.to_json()},
          {"IA", {r.ambient_intensity.r, r.ambient_intensity.g, r.ambient_intensity.b}},
          {"native_samples", u.native_samples},
          {"reused_samples", u.reused_samples},
          {"native_spp_mean", pixels ? double(u.native_samples) / pixels : 0.0},
          {"reused_spp_mean", pixels ? double(weighted) / pixels : 0.0},
          {"reused_spp_histogram", u.reused_per_pixel_histogram},
          {"peak_cache_bytes", u.peak_cache_bytes}};
}

std::string manifest_path(const FramePattern& pattern) { return pattern.prefix() + "frames.json"; }

int run_animate(const AnimateOptions& o) {
  LoadedScene loaded = load_for_command(o.scene);
  if (!loaded.scene.animation)
    throw InputError(loaded.scene.source, "",
                     "has no animation (an \"animation\" block, or node animations in a glTF file); render a still "
                     "with obscura render");
  o.render.apply(loaded);
  const Animation& animation = *loaded.scene.animation;
  const FrameRange range = parse_frame_range(o.frames, animation);

  // Outputs: numbered images, and videos made from the PNG frames (the first PNG pattern given,
  // or frames kept beside the video, VIDEO_frames/frame_####.png, so a restart skips them too).
  const std::vector<std::string> outputs = o.outputs.empty() ? std::vector<std::string>{kDefaultOutput} : o.outputs;
  std::vector<FramePattern> patterns;
  std::vector<std::string> videos;
  for (const std::string& out : outputs) {
    if (lower_extension(out) == ".mp4") {
      videos.push_back(out);
      continue;
    }
    check_image_format(out);
    patterns.emplace_back(out, "-o");
  }
  std::optional<size_t> video_frames;
  for (size_t i = 0; i < patterns.size() && !videos.empty(); ++i)
    if (is_png(patterns[i].pattern())) {
      video_frames = i;
      break;
    }
  // Every file is checked before the first frame, so a long job never fails at the end.
  for (const std::string& video : videos) {
    check_ffmpeg(video);
    check_writable(video);
  }
  if (!videos.empty() && !video_frames) {
    const std::filesystem::path video(videos.front());
    const std::filesystem::path dir = video.parent_path() / (video.stem().string() + "_frames");
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw SystemError(dir.string() + ": cannot create the video's frame directory: " + ec.message());
    patterns.emplace_back((dir / "frame_####.png").string(), "-o");
    video_frames = patterns.size() - 1;
  }

  std::map<std::string, FrameManifest> manifests;
  for (const FramePattern& p : patterns) {
    check_writable(p.path(range.first));
    check_writable(p.path(range.last));
    const std::string m = manifest_path(p);
    if (!manifests.count(m)) {
      check_writable(m);
      manifests.emplace(m, FrameManifest(m));
    }
  }
  if (!o.stats_json.empty()) check_writable(o.stats_json);

  EmbreeDevice device(loaded.render.threads);
  FrameRendererInputs reuse_inputs{device,           loaded.scene, loaded.camera, loaded.render, loaded.obscurance,
                                   o.reuse_frames, range.first,  range.last};
  std::string reuse = o.reuse;
  if (reuse.empty()) {
    // The integrator's own reuse where the animation allows it; otherwise independent frames, said once.
    reuse = default_frame_reuse(loaded.render.integrator);
    if (auto why = frame_reuse_refusal(reuse, reuse_inputs)) {
      std::fprintf(stderr, "obscura: frames rendered independently (--reuse none): %s reuse does not apply: %s\n",
                   reuse.c_str(), why->c_str());
      reuse = "none";
    }
  }
  const std::unique_ptr<FrameRenderer> renderer = make_frame_renderer(reuse, reuse_inputs);
  Progress progress;
  cancel_on_interrupt(progress);
  nlohmann::json frame_stats = nlohmann::json::array();
  int rendered = 0, skipped = 0;
  double seconds = 0;
  uint64_t rays = 0, native = 0, reused = 0;
  size_t peak_cache = 0;
  const uint64_t pixels = uint64_t(loaded.render.width) * loaded.render.height;
  {
    ProgressBar bar(progress, "animate", o.render.progress);
    for (int frame = range.first; frame <= range.last; ++frame) {
      bar.set_stage(uint64_t(frame - range.first), uint64_t(range.count()));
      const Scene posed = scene_at_frame(loaded.scene, frame);
      // Without a camera of its own the scene is framed once, at rest: a camera that followed
      // the moving bounds would shake.
      const Camera camera = posed.camera ? *posed.camera : loaded.camera;
      const std::string digest =
          hex(bake_fingerprint(posed, frame_settings(loaded, o.render, posed, camera, reuse, o.reuse_frames), BakeElements{}).digest());
      bool done = true;
      for (const FramePattern& p : patterns)
        done = done && std::filesystem::exists(p.path(frame)) && manifests.at(manifest_path(p)).vouches(p, frame, digest);
      if (done) {
        ++skipped;
        frame_stats.push_back({{"frame", frame}, {"skipped", true}});
        continue;
      }
      progress.done = 0;
      FrameRender made;
      try {
        made = renderer->render(frame, &progress);
      } catch (const Cancelled&) {
        bar.stop();
        std::fprintf(stderr,
                     "\nobscura: interrupted at frame %d; %d frames rendered and %d already there are kept; the same "
                     "command resumes\n",
                     frame, rendered, skipped);
        return 130;
      }
      const RenderResult& result = made.result;
      for (const FramePattern& p : patterns) {
        const std::string path = p.path(frame);
        if (is_png(path)) write_png(path, result.image, o.render.png_aov, ToneMap{o.render.exposure});
        else write_image(path, result.image, ToneMap{o.render.exposure});
        manifests.at(manifest_path(p)).record(p, frame, digest);
      }
      for (const auto& [path, manifest] : manifests) manifest.save();
      ++rendered;
      seconds += result.seconds;
      rays += result.rays.total();
      native += made.reuse.native_samples;
      reused += made.reuse.reused_samples;
      peak_cache = std::max(peak_cache, made.reuse.peak_cache_bytes);
      frame_stats.push_back(frame_json(frame, made, pixels));
    }
  }
  std::fprintf(stderr, "obscura: frames %d..%d: %d rendered (%.3f s, %.2f s per frame, %s rays), %d already done\n",
               range.first, range.last, rendered, seconds, rendered ? seconds / rendered : 0.0,
               format_count(rays).c_str(), skipped);
  if (reuse != "none" && rendered > 0)
    std::fprintf(stderr,
                 "obscura: --reuse %s: per pixel and frame %.2f native and %.2f reused samples; reuse caches peaked at "
                 "%.1f MiB\n",
                 reuse.c_str(), double(native) / (double(pixels) * rendered), double(reused) / (double(pixels) * rendered),
                 peak_cache / 1048576.0);
  for (const std::string& video : videos) {
    const FramePattern& frames = patterns[*video_frames];
    encode_video(frames.ffmpeg_pattern(), range.first, range.count(), animation.fps, video);
    std::fprintf(stderr, "obscura: wrote %s (%d frames at %g fps, from %s)\n", video.c_str(), range.count(),
                 animation.fps, frames.pattern().c_str());
  }
  if (!o.stats_json.empty()) {
    nlohmann::json stats = {{"scene", loaded.scene.source},
                            {"frames", {range.first, range.last}},
                            {"fps", animation.fps},
                            {"rendered", rendered},
                            {"skipped", skipped},
                            {"seconds", seconds},
                            {"rays", rays},
                            {"reuse", reuse},
                            {"reuse_frames", o.reuse_frames},
                            {"native_samples", native},
                            {"reused_samples", reused},
                            {"peak_cache_bytes", peak_cache},
                            {"outputs", outputs},
                            {"per_frame", frame_stats},
                            {"settings", {{"render", to_json(loaded.render)}, {"obscurance", to_json(loaded.obscurance)}}}};
    write_file_atomically(o.stats_json, stats.dump(2) + "\n");
  }
  return 0;
}

}  // namespace

Command add_animate_command(CLI::App& app) {
  auto o = std::make_shared<AnimateOptions>();
  CLI::App* c = app.add_subcommand("animate", "Render an animated scene's frames (numbered images and/or an .mp4 video)");
  c->add_option("scene", o->scene, "Animated scene: builtin:NAME, a .json scene with an animation block, or a glTF file")
      ->required();
  c->add_option("-o,--output", o->outputs,
                "Outputs: numbered images (frames/shot_####.png, .exr with every AOV) and/or a video (.mp4, through "
                "ffmpeg; default animation.mp4, its frames kept in animation_frames/)");
  c->add_option("--frames", o->frames, "Frames to render, A:B (inclusive), A:, :B or N (default: the animation's range)");
  c->add_option("--stats-json", o->stats_json, "Write per-frame timing, ray counts and reuse as JSON");
  c->add_option("--reuse", o->reuse,
                "What frames share (dissertation ch. 7); default: obscurance for the obscurance integrator where the "
                "animation allows it, else none. " + frame_reuse_help())
      ->check(CLI::IsMember(frame_reuse_names()));
  c->add_option("--reuse-frames", o->reuse_frames,
                "n of a group of 2n+1 neighbour frames that share samples (camera reuse; default 2)")
      ->check(CLI::Range(0u, 64u));
  o->render.add_to(*c);
  return [o] { return run_animate(*o); };
}

}  // namespace obscura::cli
