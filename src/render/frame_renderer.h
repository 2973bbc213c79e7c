// The frames of an animation, made by one of the reuse modes of `obscura animate --reuse`
// (dissertation ch. 7): independent frames, or frames that share work with their neighbours. A
// mode is one file and one line in the table of frame_renderer.cpp; the command line's choices,
// help and errors read the table.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "accel/embree_device.h"
#include "core/progress.h"
#include "render/render_job.h"
#include "render/settings.h"
#include "scene/scene.h"

namespace obscura {

// Per frame: how much of it was traced for it and how much was reused, and what that cost.
struct FrameReuseStats {
  uint64_t native_samples = 0;  // camera samples traced for this frame's own eye
  uint64_t reused_samples = 0;  // samples this frame took from other frames or from a cache
  // Pixels by reused samples per pixel: bin k counts pixels with k, the last bin k or more.
  std::vector<uint64_t> reused_per_pixel_histogram;
  size_t peak_cache_bytes = 0;  // memory of the reuse caches while this frame was made
};

struct FrameRender {
  RenderResult result;
  FrameReuseStats reuse;
};

class FrameRenderer {
 public:
  virtual ~FrameRenderer() = default;
  // The image of `frame`. Called with increasing frames, not necessarily consecutive (a restart
  // skips frames already on disk): the result never depends on which frames were asked before.
  // Throws Cancelled once progress->cancel is set.
  virtual FrameRender render(int frame, Progress* progress) = 0;
};

struct FrameRendererInputs {
  const EmbreeDevice& device;
  const Scene& scene;  // the animated scene at rest (scene.animation set)
  Camera rest_camera;  // for frames where the scene has no camera of its own
  RenderSettings render;
  ObscuranceSettings obscurance;
  uint32_t reuse_frames = 2;            // n: frame f may use the native samples of frames f-n .. f+n
  int first_frame = 0, last_frame = 0;  // the range being rendered: a group never reaches outside it
};

// Throws InputError naming --reuse for an unknown mode or one that does not apply to the
// integrator or to what the animation moves.
std::unique_ptr<FrameRenderer> make_frame_renderer(const std::string& mode, const FrameRendererInputs& in);
// Why `mode` does not apply to `in`, or nullopt where it does (InputError for an unknown mode).
std::optional<std::string> frame_reuse_refusal(const std::string& mode, const FrameRendererInputs& in);
std::vector<std::string> frame_reuse_names();
// One line per mode, for --help.
std::string frame_reuse_help();
// `obscurance` for the obscurance integrator, `none` for the others.
std::string default_frame_reuse(const std::string& integrator);

// The scene's camera at `frame`, or `rest_camera` where it has none.
Camera camera_at_frame(const Scene& posed, const Camera& rest_camera);
// A histogram with every pixel in bin `reused` (a mode that reuses the same count everywhere).
std::vector<uint64_t> uniform_reuse_histogram(uint64_t pixels, uint64_t reused);

}  // namespace obscura
