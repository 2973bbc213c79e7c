// Camera animations with obscurance reuse (render/camera_obscurance_reuse.h, dissertation 7.2):
// frames independent of the thread count and of which frames were asked before; a still camera
// gives the independent render's mean; reuse lowers the error against a converged frame; moving
// objects or lights are refused by name.
#include "render/camera_obscurance_reuse.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "core/error.h"
#include "render/render_job.h"
#include "scene/scene_at_frame.h"
#include "scene/scene_loader.h"

namespace obscura {
namespace {

constexpr int kLastFrame = 6;

// The (purely diffuse) Cornell box seen from inside (z = 0.2 of its 0 .. 0.559, so every camera
// ray hits it), the camera sliding `step` metres to the right per frame over frames
// 0 .. kLastFrame, looking straight ahead.
Scene cornell_pan(float step) {
  Scene s = load_scene("builtin:cornell-box");
  s.camera->position.z = 0.2f;
  s.camera->look_at.z = 1.0f;
  Animation a;
  a.first_frame = 0;
  a.last_frame = kLastFrame;
  const Camera c = *s.camera;
  a.camera.position.times = {0.0, double(kLastFrame)};
  a.camera.position.values = {c.position, c.position + Vec3{step * kLastFrame, 0, 0}};
  a.camera.look_at.times = {0.0, double(kLastFrame)};
  a.camera.look_at.values = {c.look_at, c.look_at + Vec3{step * kLastFrame, 0, 0}};
  s.animation = a;
  return s;
}

RenderSettings small(uint32_t spp, uint32_t threads) {
  RenderSettings r;
  r.width = 48;
  r.height = 36;
  r.spp = spp;
  r.threads = threads;
  r.seed = 5;
  return r;
}

// The analytic ambient term: the same IA whatever the seed, so independent renders with other
// seeds estimate the same image.
ObscuranceSettings analytic() {
  ObscuranceSettings o;
  o.ambient = "analytic";
  return o;
}

FrameRendererInputs inputs(const EmbreeDevice& device, const Scene& scene, const RenderSettings& r,
                           const ObscuranceSettings& o, uint32_t n) {
  return FrameRendererInputs{device, scene, *scene.camera, r, o, n, 0, kLastFrame};
}

bool same_image(const Image& a, const Image& b) {
  if (a.layers.size() != b.layers.size()) return false;
  for (size_t l = 0; l < a.layers.size(); ++l)
    if (a.layers[l].name != b.layers[l].name || !(a.layers[l].pixels == b.layers[l].pixels)) return false;
  return true;
}

double mean(const ImageLayer& l) {
  double s = 0;
  for (const Rgb& p : l.pixels) s += (double(p.r) + p.g + p.b) / 3;
  return s / l.pixels.size();
}

double mse(const ImageLayer& a, const ImageLayer& b) {
  double s = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    const Rgb d = a.pixels[i] - b.pixels[i];
    s += (double(d.r) * d.r + double(d.g) * d.g + double(d.b) * d.b) / 3;
  }
  return s / a.pixels.size();
}

TEST(CameraObscuranceReuse, SameFramesOnOneAndTwoThreads) {
  const Scene scene = cornell_pan(0.01f);
  EmbreeDevice device;
  const auto one = make_camera_obscurance_reuse(inputs(device, scene, small(2, 1), {}, 2));
  const auto two = make_camera_obscurance_reuse(inputs(device, scene, small(2, 2), {}, 2));
  for (int f = 0; f <= kLastFrame; ++f) {
    const FrameRender a = one->render(f, nullptr), b = two->render(f, nullptr);
    EXPECT_TRUE(same_image(a.result.image, b.result.image)) << "frame " << f;
    EXPECT_EQ(a.result.rays.total(), b.result.rays.total()) << "frame " << f;
    EXPECT_EQ(a.reuse.reused_samples, b.reuse.reused_samples) << "frame " << f;
    EXPECT_GT(a.reuse.reused_samples, 0u) << "frame " << f;
    // Each frame's rays are those traced for its own eye and reprojected out of it.
    EXPECT_GT(a.result.rays.reprojection, 0u) << "frame " << f;
    EXPECT_GT(a.result.rays.camera, 0u) << "frame " << f;
  }
}

TEST(CameraObscuranceReuse, FramesAskedAfterARestartEqualAFullRun) {
  const Scene scene = cornell_pan(0.01f);
  EmbreeDevice device;
  const auto full = make_camera_obscurance_reuse(inputs(device, scene, small(2, 0), {}, 2));
  std::vector<Image> frames;
  for (int f = 0; f <= kLastFrame; ++f) frames.push_back(full->render(f, nullptr).result.image);
  // As after a restart that found frames 0, 1, 3 and 4 on disk.
  const auto resumed = make_camera_obscurance_reuse(inputs(device, scene, small(2, 0), {}, 2));
  for (int f : {2, 5, 6}) EXPECT_TRUE(same_image(resumed->render(f, nullptr).result.image, frames[f])) << "frame " << f;
  EXPECT_THROW(resumed->render(6, nullptr), InputError);  // frames are asked in increasing order
}

TEST(CameraObscuranceReuse, CancelledFrameIsMadeAgainFromScratch) {
  const Scene scene = cornell_pan(0.01f);
  EmbreeDevice device;
  const auto full = make_camera_obscurance_reuse(inputs(device, scene, small(2, 0), {}, 2));
  std::vector<Image> frames;
  for (int f = 0; f <= 3; ++f) frames.push_back(full->render(f, nullptr).result.image);
  const auto cancelled = make_camera_obscurance_reuse(inputs(device, scene, small(2, 0), {}, 2));
  EXPECT_TRUE(same_image(cancelled->render(0, nullptr).result.image, frames[0]));
  Progress progress;
  progress.cancel = true;
  EXPECT_THROW(cancelled->render(1, &progress), Cancelled);
  // The half-made group is dropped: the same frame asked again is the full run's.
  progress.cancel = false;
  EXPECT_TRUE(same_image(cancelled->render(1, &progress).result.image, frames[1]));
  EXPECT_EQ(progress.done, progress.total);
  EXPECT_TRUE(same_image(cancelled->render(3, nullptr).result.image, frames[3]));
}

// With every eye the same, frame 2's group (frames 0 .. 4) reprojects every diffuse hit into its
// own pixel: the frame is the mean of 5 x spp samples per pixel and must have the independent
// render's expectation. The image mean's standard error: pixels are independent, so
// Var(mean) = sum Var(pixel) / N^2, and Var(pixel) is half the expected squared difference of the
// same pixel in two independent renders (seeds 5 and 6). The reused frame's variance is a fifth of
// that (five frames' independent samples), so the difference of the two means has variance
// 1.2 Var(mean); 4 sigma fails by chance with probability 6e-5.
TEST(CameraObscuranceReuse, StillCameraHasTheIndependentRendersMean) {
  const Scene scene = cornell_pan(0.0f);
  EmbreeDevice device;
  const RenderSettings r = small(2, 0);
  const auto reuse = make_camera_obscurance_reuse(inputs(device, scene, r, analytic(), 2));
  FrameRender frame;
  for (int f = 0; f <= 2; ++f) frame = reuse->render(f, nullptr);
  const Scene posed = scene_at_frame(scene, 2);
  const RayScene rs(device, posed);
  RenderSettings r2 = r;
  r2.seed = 6;
  const RenderResult a = render_image(rs, *posed.camera, r, analytic(), nullptr);
  const RenderResult b = render_image(rs, *posed.camera, r2, analytic(), nullptr);
  for (size_t layer : {size_t(0), size_t(1)}) {  // final, obscurance
    const ImageLayer& ra = a.image.layers[layer];
    const double n = double(ra.pixels.size());
    const double var_mean = mse(ra, b.image.layers[layer]) / 2 / n;
    const double sigma = std::sqrt(1.2 * var_mean);
    EXPECT_GT(sigma, 0);
    EXPECT_NEAR(mean(frame.result.image.layers[layer]), mean(ra), 4 * sigma) << ra.name;
  }
  // Each native diffuse hit of frames 0, 1, 3, 4 lands in its own pixel: 4 x spp reused per pixel
  // (a few jitters on a pixel's very edge may round into the next one).
  const uint64_t pixels = uint64_t(r.width) * r.height;
  EXPECT_EQ(frame.reuse.native_samples, pixels * r.spp);
  EXPECT_NEAR(double(frame.reuse.reused_samples), double(pixels * 4 * r.spp), 0.01 * pixels * 4 * r.spp);
  EXPECT_GT(frame.reuse.reused_per_pixel_histogram.at(4 * r.spp), pixels * 9 / 10);
  EXPECT_GT(frame.reuse.peak_cache_bytes, 5 * pixels * 18 * sizeof(int64_t));  // five frames' sums
}

// A panning camera over the diffuse box: frame 3 of a group of 7 (n = 3) against a converged
// render of the same eye (512 spp: its own variance is 1/256 of a 2 spp frame's), and an
// independent 2 spp frame against the same reference. Reusing six neighbours' diffuse hits leaves
// about 1/7 of the noise where every eye sees the surface and the native noise where the pan
// uncovers it (a few columns): an MSE ratio near 0.2. The MSE of 1,728 pixels is itself known to a
// few per cent, so 0.5 leaves a wide margin and still fails if reprojected samples were lost or
// misplaced (a frame of its own samples only has ratio 1; samples put one pixel off add the
// image's gradient).
TEST(CameraObscuranceReuse, ReuseLowersTheErrorOfADiffuseFrame) {
  const Scene scene = cornell_pan(0.004f);
  EmbreeDevice device;
  const RenderSettings r = small(2, 0);
  const auto reuse = make_camera_obscurance_reuse(inputs(device, scene, r, analytic(), 3));
  FrameRender frame;
  for (int f = 0; f <= 3; ++f) frame = reuse->render(f, nullptr);
  const Scene posed = scene_at_frame(scene, 3);
  const RayScene rs(device, posed);
  RenderSettings converged = r;
  converged.spp = 512;
  converged.seed = 99;
  const RenderResult reference = render_image(rs, *posed.camera, converged, analytic(), nullptr);
  const RenderResult independent = render_image(rs, *posed.camera, r, analytic(), nullptr);
  const double reused_mse = mse(frame.result.image.layers[0], reference.image.layers[0]);
  const double independent_mse = mse(independent.image.layers[0], reference.image.layers[0]);
  EXPECT_LT(reused_mse, 0.5 * independent_mse) << "reused " << reused_mse << ", independent " << independent_mse;
  EXPECT_GT(frame.reuse.reused_samples, uint64_t(r.width) * r.height * r.spp * 5);  // of at most 6 per native
}

TEST(CameraObscuranceReuse, MovingObjectsLightsAndOtherIntegratorsAreRefused) {
  EmbreeDevice device;
  const Scene moving = load_scene("builtin:cornell-moving");
  FrameRendererInputs in{
      device, moving, *moving.camera, small(2, 0), {}, 2, moving.animation->first_frame, moving.animation->last_frame};
  ASSERT_TRUE(camera_obscurance_reuse_refusal(in));
  EXPECT_NE(camera_obscurance_reuse_refusal(in)->find("moves"), std::string::npos);
  try {
    make_camera_obscurance_reuse(in);
    ADD_FAILURE() << "a moving object was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--reuse"), std::string::npos) << e.what();
  }
  Scene lit = cornell_pan(0.01f);
  lit.animation->point_lights.push_back({});
  EXPECT_TRUE(camera_obscurance_reuse_refusal(inputs(device, lit, small(2, 0), {}, 2)));
  const Scene pan = cornell_pan(0.01f);
  RenderSettings pt = small(2, 0);
  pt.integrator = "pathtrace";
  EXPECT_TRUE(camera_obscurance_reuse_refusal(inputs(device, pan, pt, {}, 2)));
  EXPECT_FALSE(camera_obscurance_reuse_refusal(inputs(device, pan, small(2, 0), {}, 2)));
}

TEST(CameraObscuranceReuse, TheObscuranceModeReprojectsWhenTheCameraMoves) {
  const Scene scene = cornell_pan(0.01f);
  EmbreeDevice device;
  const auto frames = make_frame_renderer("obscurance", inputs(device, scene, small(2, 0), {}, 2));
  const FrameRender f = frames->render(0, nullptr);
  EXPECT_GT(f.reuse.reused_samples, 0u);
  EXPECT_GT(f.result.rays.reprojection, 0u);
  Scene lit = cornell_pan(0.01f);
  lit.animation->point_lights.push_back({});
  try {
    make_frame_renderer("obscurance", inputs(device, lit, small(2, 0), {}, 2));
    ADD_FAILURE() << "a camera and light animation was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--reuse"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("lights"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace obscura
