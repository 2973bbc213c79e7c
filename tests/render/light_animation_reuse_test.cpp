// --reuse obscurance on light animations (dissertation 7.3): frames lit from one recording of the
// paths and their W must equal from-scratch renders of the same frames bit for bit, trace only
// shadow rays after the first, and refuse animations where hits do not hold still.
#include <gtest/gtest.h>

#include <cstring>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "core/error.h"
#include "render/frame_renderer.h"
#include "render/light_animation_reuse.h"
#include "render/recorded_paths.h"
#include "render/render_job.h"
#include "scene/auto_camera.h"
#include "scene/scene_at_frame.h"
#include "scene/scene_loader.h"

namespace obscura {
namespace {

struct Settings {
  RenderSettings render;
  ObscuranceSettings obscurance;
};

Settings small(uint32_t threads = 2) {
  Settings s;
  s.render.width = 40;
  s.render.height = 30;
  s.render.spp = 2;
  s.render.threads = threads;
  s.render.seed = 7;
  s.obscurance.rays = 4;
  return s;
}

Camera camera_of(const Scene& scene) { return scene.camera ? *scene.camera : frame_bounds(scene.shared_bounds()); }

FrameRendererInputs inputs(const EmbreeDevice& device, const Scene& scene, const Settings& s) {
  return {device, scene, camera_of(scene), s.render, s.obscurance, 2, scene.animation->first_frame,
          scene.animation->last_frame};
}

RenderResult from_scratch(const EmbreeDevice& device, const Scene& scene, int frame, const Settings& s) {
  const Scene posed = scene_at_frame(scene, frame);
  const RayScene rays(device, posed);
  return render_image(rays, camera_at_frame(posed, camera_of(scene)), s.render, s.obscurance, nullptr);
}

// Layers that differ, by name, with the first differing pixel; empty when every bit agrees.
std::string bit_differences(const Image& a, const Image& b) {
  if (a.layers.size() != b.layers.size()) return "layer counts differ";
  std::string out;
  for (size_t l = 0; l < a.layers.size(); ++l) {
    const auto& pa = a.layers[l].pixels;
    const auto& pb = b.layers[l].pixels;
    for (size_t i = 0; i < pa.size(); ++i)
      if (std::memcmp(&pa[i], &pb[i], sizeof(Rgb)) != 0) {
        out += a.layers[l].name + " at pixel " + std::to_string(i) + " (" + std::to_string(pa[i].r) + " vs " +
               std::to_string(pb[i].r) + "); ";
        break;
      }
  }
  return out;
}

// The kitchen's candle circles the vase while the ceiling lamp dims; mirror, glass and wax on the
// table. Frames asked out of step (as a restart does) under three ambient terms.
TEST(LightAnimationReuse, FramesEqualFromScratchRendersBitForBit) {
  const Scene scene = load_scene("builtin:kitchen-vase-lamp");
  const EmbreeDevice device;
  for (const char* ambient : {"analytic", "lightshot", "local"}) {
    Settings s = small();
    s.obscurance.ambient = ambient;
    s.obscurance.lightshot_paths = 20000;
    const auto renderer = make_frame_renderer("obscurance", inputs(device, scene, s));
    for (int frame : {3, 4, 30, 48}) {
      const FrameRender reused = renderer->render(frame, nullptr);
      const RenderResult scratch = from_scratch(device, scene, frame, s);
      EXPECT_EQ(bit_differences(reused.result.image, scratch.image), "") << ambient << ", frame " << frame;
      // Every shadow ray of the from-scratch frame is traced or remembered from an earlier frame.
      EXPECT_EQ(reused.result.rays.shadow + reused.result.rays.shadow_remembered, scratch.rays.shadow)
          << ambient << ", frame " << frame;
    }
  }
}

TEST(LightAnimationReuse, LaterFramesTraceOnlyShadowRays) {
  const Scene scene = load_scene("builtin:kitchen-vase-lamp");
  const EmbreeDevice device;
  const Settings s = small();
  const auto renderer = make_frame_renderer("obscurance", inputs(device, scene, s));
  const FrameRender first = renderer->render(0, nullptr);
  const FrameRender second = renderer->render(1, nullptr);
  const uint64_t samples = uint64_t(s.render.width) * s.render.height * s.render.spp;
  EXPECT_EQ(first.reuse.native_samples, samples);
  EXPECT_EQ(first.reuse.reused_samples, 0u);
  EXPECT_GT(first.result.rays.obscurance, samples);  // W of every diffuse first hit, 4 rays each
  EXPECT_EQ(first.result.rays.camera, samples);
  EXPECT_EQ(second.reuse.native_samples, 0u);
  EXPECT_EQ(second.reuse.reused_samples, samples);
  EXPECT_EQ(second.result.rays.camera, 0u);
  EXPECT_EQ(second.result.rays.obscurance, 0u);
  EXPECT_EQ(second.result.rays.specular, 0u);
  EXPECT_GT(second.result.rays.shadow, 0u);
  // Rays to the ceiling lamp (still, only dimming) are remembered; those to the candle are traced.
  EXPECT_GT(second.result.rays.shadow_remembered, second.result.rays.shadow / 2);
  EXPECT_GT(second.reuse.peak_cache_bytes, samples * sizeof(RecordedHit));
  ASSERT_EQ(second.reuse.reused_per_pixel_histogram.size(), s.render.spp + 1);
  EXPECT_EQ(second.reuse.reused_per_pixel_histogram.back(), uint64_t(s.render.width) * s.render.height);
  // The candle moved: the frames differ.
  EXPECT_NE(bit_differences(first.result.image, second.result.image), "");
}

TEST(LightAnimationReuse, SameFramesOnOneAndTwoThreads) {
  const Scene scene = load_scene("builtin:kitchen-vase-lamp");
  const EmbreeDevice device;
  const auto one = make_frame_renderer("obscurance", inputs(device, scene, small(1)));
  const auto two = make_frame_renderer("obscurance", inputs(device, scene, small(2)));
  for (int frame : {0, 20})
    EXPECT_EQ(bit_differences(one->render(frame, nullptr).result.image, two->render(frame, nullptr).result.image), "")
        << "frame " << frame;
}

TEST(LightAnimationReuse, CancelledRecordingThrowsAndKeepsNothing) {
  const Scene scene = load_scene("builtin:kitchen-vase-lamp");
  const EmbreeDevice device;
  const Settings s = small();
  const auto renderer = make_frame_renderer("obscurance", inputs(device, scene, s));
  Progress cancelled;
  cancelled.cancel = true;
  EXPECT_THROW(renderer->render(0, &cancelled), Cancelled);
  // A later frame still records from scratch and equals the from-scratch render.
  const FrameRender after = renderer->render(5, nullptr);
  EXPECT_EQ(after.reuse.native_samples, uint64_t(s.render.width) * s.render.height * s.render.spp);
  EXPECT_EQ(bit_differences(after.result.image, from_scratch(device, scene, 5, s).image), "");
}

TEST(LightAnimationReuse, RefusesWhatItCannotReuse) {
  const EmbreeDevice device;
  const Scene moving = load_scene("builtin:cornell-moving");
  const auto why_moving = light_animation_reuse_refusal(inputs(device, moving, small()));
  ASSERT_TRUE(why_moving);
  EXPECT_NE(why_moving->find("'ball' moves"), std::string::npos) << *why_moving;
  try {
    make_frame_renderer("obscurance", inputs(device, moving, small()));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--reuse"), std::string::npos) << e.what();
  }

  const Scene lamp = load_scene("builtin:kitchen-vase-lamp");
  Settings pathtrace = small();
  pathtrace.render.integrator = "pathtrace";
  EXPECT_TRUE(light_animation_reuse_refusal(inputs(device, lamp, pathtrace)));
  Settings sparse = small();
  sparse.obscurance.sparse = SparseSettings{};
  EXPECT_TRUE(light_animation_reuse_refusal(inputs(device, lamp, sparse)));
  Scene camera_moves = lamp;
  camera_moves.animation->camera.position.times = {0, 48};
  camera_moves.animation->camera.position.values = {{0.5f, 1.2f, -0.3f}, {0.6f, 1.2f, -0.3f}};
  const auto why_camera = light_animation_reuse_refusal(inputs(device, camera_moves, small()));
  ASSERT_TRUE(why_camera);
  EXPECT_NE(why_camera->find("camera"), std::string::npos) << *why_camera;
  EXPECT_FALSE(light_animation_reuse_refusal(inputs(device, lamp, small())));
}

}  // namespace
}  // namespace obscura
