// Path-traced camera reuse (render/path_reuse.h, dissertation 7.1): on a glossy plane under an
// area light, seen by a camera sliding sideways, `mis` has the independent renders' mean over the
// highlight (within the error measured over seeds) while `havran`'s plain average is measurably
// off there; on the same plane made diffuse the two agree; frames do not depend on the thread
// count or on the frames asked before; other integrators and moving lights are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "core/error.h"
#include "geometry/primitives.h"
#include "render/path_reuse.h"
#include "render/render_job.h"
#include "scene/scene_at_frame.h"
#include "support/analytic_scenes.h"

namespace obscura {
namespace {

constexpr int kLastFrame = 4, kTarget = 2;

// A plane (glossy or diffuse) under a small area lamp and a point light, the camera sliding
// 0.2 to the right per frame over frames 0 .. 4, looking at the highlight.
Scene sliding_view(bool glossy) {
  Scene s = testing::glossy_plane(Rgb(0.8f), 40.0f, 3.0f);
  if (!glossy) {
    s.materials[0].glossy = 0;
    s.materials[0].diffuse = 1;
    s.materials[0].color = Rgb(0.6f);
  }
  Material lamp;
  lamp.name = "lamp";
  lamp.color = Rgb(0.0f);
  lamp.emission = Rgb(8.0f);
  const uint32_t lm = s.add_material(lamp);
  s.objects.push_back({"lamp", make_quad({-0.15f, 0.9f, -0.15f}, {0.3f, 0, 0}, {0, 0, 0.3f}), lm});
  s.point_lights.push_back({{0.6f, 0.7f, 0.2f}, Rgb(0.5f), "fill"});
  Camera c;
  c.position = {-0.24f, 0.8f, 1.1f};
  c.look_at = {-0.24f, 0.0f, 0.0f};
  c.fov_degrees = 50;
  s.camera = c;
  Animation a;
  a.first_frame = 0;
  a.last_frame = kLastFrame;
  a.camera.position.times = {0.0, double(kLastFrame)};
  a.camera.position.values = {c.position, c.position + Vec3{0.2f * kLastFrame, 0, 0}};
  a.camera.look_at.times = {0.0, double(kLastFrame)};
  a.camera.look_at.values = {c.look_at, c.look_at + Vec3{0.2f * kLastFrame, 0, 0}};
  s.animation = a;
  return s;
}

RenderSettings small(uint64_t seed, uint32_t threads = 0) {
  RenderSettings r;
  r.integrator = "pathtrace";
  r.width = 32;
  r.height = 24;
  r.spp = 4;
  r.seed = seed;
  r.threads = threads;
  return r;
}

FrameRendererInputs inputs(const EmbreeDevice& device, const Scene& scene, const RenderSettings& r, uint32_t n = 2) {
  return FrameRendererInputs{device, scene, *scene.camera, r, ObscuranceSettings{}, n, 0, kLastFrame};
}

double luminance_mean(const ImageLayer& l, const std::vector<size_t>& region) {
  double s = 0;
  for (size_t p : region) s += l.pixels[p].luminance();
  return s / region.size();
}

struct Estimate {
  double mean = 0, error = 0;
};
Estimate over_seeds(const std::vector<double>& v) {
  double s = 0, s2 = 0;
  for (double x : v) s += x, s2 += x * x;
  const double n = v.size(), m = s / n;
  return {m, std::sqrt(std::max(0.0, s2 / n - m * m) * n / (n - 1) / n)};
}

// Per seed: the region means of the independent render of the target frame and of both modes.
struct Runs {
  std::vector<double> independent, havran, mis, difference;  // difference: havran - mis, paired by seed
};
Runs run(const Scene& scene, const std::vector<size_t>& region, int seeds) {
  EmbreeDevice device;
  const Scene posed = scene_at_frame(scene, kTarget);
  const RayScene rs(device, posed);
  Runs out;
  for (int s = 0; s < seeds; ++s) {
    out.independent.push_back(
        luminance_mean(render_image(rs, *posed.camera, small(1000 + s), {}, nullptr).image.layers[0], region));
    const double h = luminance_mean(make_path_reuse(inputs(device, scene, small(s)), PathReuseWeighting::kHavran)
                                        ->render(kTarget, nullptr).result.image.layers[0], region);
    const double m = luminance_mean(make_path_reuse(inputs(device, scene, small(s)), PathReuseWeighting::kMis)
                                        ->render(kTarget, nullptr).result.image.layers[0], region);
    out.havran.push_back(h);
    out.mis.push_back(m);
    out.difference.push_back(h - m);
  }
  return out;
}

// The highlight: pixels of a converged independent render above half its brightest.
std::vector<size_t> highlight(const Scene& scene) {
  EmbreeDevice device;
  const Scene posed = scene_at_frame(scene, kTarget);
  const RayScene rs(device, posed);
  RenderSettings r = small(77);
  r.spp = 256;
  const ImageLayer l = render_image(rs, *posed.camera, r, {}, nullptr).image.layers[0];
  float top = 0;
  for (const Rgb& p : l.pixels) top = std::max(top, p.luminance());
  std::vector<size_t> region;
  for (size_t p = 0; p < l.pixels.size(); ++p)
    if (l.pixels[p].luminance() > 0.5f * top) region.push_back(p);
  return region;
}

TEST(PathReuse, MisIsUnbiasedOnAGlossyPlaneAndHavranIsNot) {
  const Scene scene = sliding_view(true);
  const std::vector<size_t> region = highlight(scene);
  ASSERT_GE(region.size(), 4u);
  ASSERT_LT(region.size(), 200u) << "a highlight, not the whole plane";
  const Runs r = run(scene, region, 12);
  const Estimate ind = over_seeds(r.independent), mis = over_seeds(r.mis), hav = over_seeds(r.havran);
  const double mis_error = std::hypot(ind.error, mis.error), hav_error = std::hypot(ind.error, hav.error);
  std::cout << "highlight of " << region.size() << " pixels: independent " << ind.mean << " +- " << ind.error << ", mis "
            << mis.mean << " +- " << mis.error << ", havran " << hav.mean << " +- " << hav.error << "\n";
  EXPECT_NEAR(mis.mean, ind.mean, 4.5 * mis_error);
  EXPECT_GT(std::fabs(hav.mean - ind.mean), 6 * hav_error) << "havran's plain average is biased on glossy surfaces";
}

TEST(PathReuse, HavranEqualsMisOnADiffusePlane) {
  const Scene scene = sliding_view(false);
  std::vector<size_t> region(size_t(small(0).width) * small(0).height);
  for (size_t p = 0; p < region.size(); ++p) region[p] = p;
  const Runs r = run(scene, region, 8);
  const Estimate ind = over_seeds(r.independent), mis = over_seeds(r.mis), diff = over_seeds(r.difference);
  std::cout << "diffuse: independent " << ind.mean << " +- " << ind.error << ", mis " << mis.mean << " +- " << mis.error
            << ", havran - mis " << diff.mean << " +- " << diff.error << "\n";
  EXPECT_NEAR(diff.mean, 0.0, 4.5 * diff.error);
  EXPECT_NEAR(mis.mean, ind.mean, 4.5 * std::hypot(ind.error, mis.error));
}

TEST(PathReuse, FramesDoNotDependOnThreadsOrOnFramesAskedBefore) {
  const Scene scene = sliding_view(true);
  EmbreeDevice device;
  for (PathReuseWeighting w : {PathReuseWeighting::kHavran, PathReuseWeighting::kMis}) {
    const auto one = make_path_reuse(inputs(device, scene, small(3, 1)), w);
    const auto two = make_path_reuse(inputs(device, scene, small(3, 2)), w);
    const auto skip = make_path_reuse(inputs(device, scene, small(3, 2)), w);
    FrameRender a, b;
    for (int f = 0; f <= kTarget; ++f) a = one->render(f, nullptr), b = two->render(f, nullptr);
    const FrameRender c = skip->render(kTarget, nullptr);  // a restart: frames 0 and 1 never asked
    for (size_t l = 0; l < a.result.image.layers.size(); ++l) {
      EXPECT_TRUE(a.result.image.layers[l].pixels == b.result.image.layers[l].pixels) << "layer " << l;
      EXPECT_TRUE(a.result.image.layers[l].pixels == c.result.image.layers[l].pixels) << "layer " << l;
    }
    EXPECT_EQ(a.result.rays.total(), b.result.rays.total());
    EXPECT_GT(a.result.rays.reprojection, 0u);
    EXPECT_EQ(a.reuse.native_samples, uint64_t(32 * 24 * 4));
    EXPECT_GT(a.reuse.reused_samples, a.reuse.native_samples) << "most of four neighbours' samples land";
    uint64_t pixels = 0;
    for (uint64_t c : a.reuse.reused_per_pixel_histogram) pixels += c;
    EXPECT_EQ(pixels, uint64_t(32 * 24));
    EXPECT_GT(a.reuse.peak_cache_bytes, size_t(32 * 24) * sizeof(Rgb) * 3);
  }
}

TEST(PathReuse, RefusesOtherIntegratorsAndMovingLights) {
  Scene scene = sliding_view(true);
  EmbreeDevice device;
  RenderSettings r = small(0);
  r.integrator = "obscurance";
  try {
    make_path_reuse(inputs(device, scene, r), PathReuseWeighting::kMis);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--reuse"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("pathtrace"), std::string::npos) << e.what();
  }
  PointLightTracks track;
  track.position.times = {0.0, 4.0};
  track.position.values = {Vec3(0, 1, 0), Vec3(1, 1, 0)};
  scene.animation->point_lights.push_back(track);
  EXPECT_THROW(make_path_reuse(inputs(device, scene, small(0)), PathReuseWeighting::kHavran), InputError);
}

}  // namespace
}  // namespace obscura
