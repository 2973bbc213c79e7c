#include "render/frame_renderer.h"

#include "core/error.h"
#include "render/camera_obscurance_reuse.h"
#include "render/independent_frames.h"
#include "render/light_animation_reuse.h"
#include "render/path_reuse.h"

namespace obscura {

namespace {

// `obscurance`: light animations reuse recorded paths (7.3), camera animations reproject diffuse
// hits into the neighbouring eyes (7.2).
bool camera_moves(const FrameRendererInputs& in) { return in.scene.animation && !in.scene.animation->camera.empty(); }
std::optional<std::string> obscurance_reuse_refusal(const FrameRendererInputs& in) {
  return camera_moves(in) ? camera_obscurance_reuse_refusal(in) : light_animation_reuse_refusal(in);
}
std::unique_ptr<FrameRenderer> make_obscurance_reuse(const FrameRendererInputs& in) {
  return camera_moves(in) ? make_camera_obscurance_reuse(in) : make_light_animation_reuse(in);
}

// `havran` and `mis`: path-traced camera animations reuse first hits between neighbour frames (7.1).
std::unique_ptr<FrameRenderer> make_havran_reuse(const FrameRendererInputs& in) {
  return make_path_reuse(in, PathReuseWeighting::kHavran);
}
std::unique_ptr<FrameRenderer> make_mis_reuse(const FrameRendererInputs& in) {
  return make_path_reuse(in, PathReuseWeighting::kMis);
}

std::optional<std::string> never_refused(const FrameRendererInputs&) { return std::nullopt; }

struct Entry {
  const char* name;
  const char* help;
  std::optional<std::string> (*refusal)(const FrameRendererInputs&);
  std::unique_ptr<FrameRenderer> (*make)(const FrameRendererInputs&);
};

const Entry kRegistry[] = {
    {"none", "every frame from scratch", &never_refused, &make_independent_frames},
    {"obscurance",
     "obscurance integrator: a light animation (camera and objects still) traces hits and W once and relights them "
     "per frame, bit for bit the frames of `render --frame N` (7.3); a camera animation (objects and lights still) "
     "adds each diffuse hit to the frames of --reuse-frames neighbours where their eyes see it (7.2)",
     &obscurance_reuse_refusal, &make_obscurance_reuse},
    {"havran",
     "path tracer, camera animation: first hits reprojected into the frames within --reuse-frames, averaged plainly "
     "(Havran et al.; biased on glossy surfaces, 7.1)",
     &path_reuse_refusal, &make_havran_reuse},
    {"mis",
     "path tracer, camera animation: the same reprojected hits weighted by multiple importance sampling over the "
     "eyes' densities (eq. 7.13), unbiased for any BRDF",
     &path_reuse_refusal, &make_mis_reuse},
};

const Entry& entry(const std::string& mode) {
  for (const Entry& e : kRegistry)
    if (mode == e.name) return e;
  std::string names;
  for (const Entry& e : kRegistry) names += std::string(names.empty() ? "" : ", ") + e.name;
  throw InputError("", "--reuse", "unknown reuse mode '" + mode + "' (choose " + names + ")");
}

}  // namespace

std::unique_ptr<FrameRenderer> make_frame_renderer(const std::string& mode, const FrameRendererInputs& in) {
  const Entry& e = entry(mode);
  if (auto why = e.refusal(in)) throw InputError("", "--reuse", mode + ": " + *why);
  return e.make(in);
}

std::optional<std::string> frame_reuse_refusal(const std::string& mode, const FrameRendererInputs& in) {
  return entry(mode).refusal(in);
}

std::vector<std::string> frame_reuse_names() {
  std::vector<std::string> names;
  for (const Entry& e : kRegistry) names.push_back(e.name);
  return names;
}

std::string frame_reuse_help() {
  std::string help;
  for (const Entry& e : kRegistry) help += std::string(help.empty() ? "" : "; ") + e.name + ": " + e.help;
  return help;
}

std::string default_frame_reuse(const std::string& integrator) {
  return integrator == "obscurance" ? "obscurance" : "none";
}

Camera frame_camera(const Scene& posed, const Camera& rest_camera) {
  return posed.camera ? *posed.camera : rest_camera;
}

std::vector<uint64_t> uniform_reuse_histogram(uint64_t pixels, uint64_t reused) {
  std::vector<uint64_t> histogram(reused + 1, 0);
  histogram[reused] = pixels;
  return histogram;
}

}  // namespace obscura
