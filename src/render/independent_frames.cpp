#include "render/independent_frames.h"

#include "accel/ray_scene.h"
#include "scene/scene_at_frame.h"

namespace obscura {

namespace {

class IndependentFrames final : public FrameRenderer {
 public:
  explicit IndependentFrames(const FrameRendererInputs& in) : in_(in) {}

  FrameRender render(int frame, Progress* progress) override {
    const Scene posed = scene_at_frame(in_.scene, frame);
    const RayScene scene(in_.device, posed);
    FrameRender out;
    out.result = render_image(scene, camera_at_frame(posed, in_.rest_camera), in_.render, in_.obscurance, progress);
    out.result.seconds += scene.build_seconds();
    const uint64_t pixels = uint64_t(in_.render.width) * in_.render.height;
    out.reuse.native_samples = pixels * in_.render.spp;
    out.reuse.reused_per_pixel_histogram = uniform_reuse_histogram(pixels, 0);
    return out;
  }

 private:
  FrameRendererInputs in_;
};

}  // namespace

std::unique_ptr<FrameRenderer> make_independent_frames(const FrameRendererInputs& in) {
  return std::make_unique<IndependentFrames>(in);
}

}  // namespace obscura
