// Whole-image properties of the integrators: determinism across thread counts, the furnace test
// (closed uniform enclosure with uniform emission: L = Le / (1 - a) everywhere), and AOV algebra.
#include <gtest/gtest.h>

#include <cmath>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "core/error.h"
#include "core/frame.h"
#include "render/pinhole_camera.h"
#include "render/render_job.h"
#include "sampling/hash.h"
#include "sampling/sampler.h"
#include "sampling/warp.h"
#include "geometry/primitives.h"
#include "scene/scene_loader.h"
#include "support/analytic_scenes.h"

namespace obscura {
namespace {

RenderSettings small(const std::string& integrator, uint32_t threads) {
  RenderSettings r;
  r.integrator = integrator;
  r.width = 40;
  r.height = 30;
  r.spp = 4;
  r.threads = threads;
  r.seed = 17;
  return r;
}

TEST(Render, SameImageOnOneAndTwoThreads) {
  const Scene scene = load_scene("builtin:cornell-box");
  EmbreeDevice device;
  const RayScene rs(device, scene);
  for (const char* integrator : {"obscurance", "pathtrace", "ao"}) {
    ObscuranceSettings obs;
    const RenderResult one = render_image(rs, *scene.camera, small(integrator, 1), obs, nullptr);
    const RenderResult two = render_image(rs, *scene.camera, small(integrator, 2), obs, nullptr);
    ASSERT_EQ(one.image.layers.size(), two.image.layers.size());
    for (size_t l = 0; l < one.image.layers.size(); ++l)
      EXPECT_TRUE(one.image.layers[l].pixels == two.image.layers[l].pixels)
          << integrator << " layer " << one.image.layers[l].name;
    EXPECT_EQ(one.rays.total(), two.rays.total());
    EXPECT_GT(one.rays.total(), 0u);
  }
}

TEST(Render, DifferentSeedsGiveDifferentNoise) {
  const Scene scene = load_scene("builtin:cornell-box");
  EmbreeDevice device;
  const RayScene rs(device, scene);
  RenderSettings a = small("obscurance", 0), b = a;
  b.seed = a.seed + 1;
  const RenderResult ra = render_image(rs, *scene.camera, a, {}, nullptr);
  const RenderResult rb = render_image(rs, *scene.camera, b, {}, nullptr);
  EXPECT_FALSE(ra.image.layers[0].pixels == rb.image.layers[0].pixels);
}

// Mean and standard error over the pixels of one channel of a layer; pixels are independent.
std::pair<double, double> mean_and_error(const ImageLayer& layer, int channel) {
  double sum = 0, sum2 = 0;
  for (const Rgb& p : layer.pixels) sum += p[channel], sum2 += double(p[channel]) * p[channel];
  const double n = layer.pixels.size(), mean = sum / n;
  const double var = std::max(0.0, sum2 / n - mean * mean) * n / (n - 1);
  return {mean, std::sqrt(var / n)};
}

TEST(Furnace, PathTracerConvergesToEmissionOverOneMinusAlbedo) {
  const Scene scene = load_scene("builtin:furnace");
  const Material& m = scene.materials[scene.objects[0].material];
  EmbreeDevice device;
  const RayScene rs(device, scene);
  RenderSettings r = small("pathtrace", 0);
  r.width = r.height = 32;
  r.spp = 16;
  const RenderResult result = render_image(rs, *scene.camera, r, {}, nullptr);
  for (int c = 0; c < 3; ++c) {
    const double expected = m.emission[c] / (1.0 - m.color[c]);
    const auto [mean, error] = mean_and_error(result.image.layers[0], c);
    EXPECT_NEAR(mean, expected, 4.5 * error) << "channel " << c;
    EXPECT_LT(error, 0.02 * expected) << "too noisy to tell";
  }
}

// The ambient term is built so that a closed uniform enclosure comes out right too: with dmax
// so small that no obscurance ray hits, W = Rave = a and L = Le + a Le + a * a Le / (1 - a).
TEST(Furnace, ObscurancesMatchTheClosedFormWhenNothingIsWithinDmax) {
  const Scene scene = load_scene("builtin:furnace");
  const Material& m = scene.materials[scene.objects[0].material];
  EmbreeDevice device;
  const RayScene rs(device, scene);
  RenderSettings r = small("obscurance", 0);
  r.width = r.height = 32;
  ObscuranceSettings obs;
  obs.dmax = 1e-4f;
  obs.ambient = "analytic";  // exact here; the measured terms are checked in ambient_field_test
  const RenderResult result = render_image(rs, *scene.camera, r, obs, nullptr);
  for (int c = 0; c < 3; ++c) {
    const double expected = m.emission[c] / (1.0 - m.color[c]);
    const auto [mean, error] = mean_and_error(result.image.layers[0], c);
    EXPECT_NEAR(mean, expected, 4.5 * error + 1e-4) << "channel " << c;
  }
}

// With --expand-direct the furnace still comes out right: VPLs on a sphere light every point of it
// alike (cos_p cos_v / d^2 = 1 / (4 R^2) for any two points), so they add the first bounce a a Le
// exactly, at every distance; IA then keeps only the later bounces, a Le / (1 - a), whether
// analytic (Rave x eq. 4.2) or shot from the lights (the second and later hits).
TEST(Furnace, ExpandDirectAddsTheFirstBounceAndIAKeepsTheRest) {
  const Scene scene = load_scene("builtin:furnace");
  const Material& m = scene.materials[scene.objects[0].material];
  EmbreeDevice device;
  const RayScene rs(device, scene);
  RenderSettings r = small("obscurance", 0);
  r.width = r.height = 32;
  for (const char* ambient : {"analytic", "lightshot"}) {
    ObscuranceSettings obs;
    obs.dmax = 1e-4f;  // W = Rave; and every VPL lies far beyond dmax
    obs.expand_direct = true;
    obs.ambient = ambient;
    obs.lightshot_paths = 20000;
    const RenderResult result = render_image(rs, *scene.camera, r, obs, nullptr);
    ASSERT_TRUE(result.lightshot.has_value());
    ASSERT_EQ(result.lightshot->vpls.size(), obs.vpls);
    for (int c = 0; c < 3; ++c) {
      const double a = m.color[c], expected = m.emission[c] / (1.0 - a);
      EXPECT_NEAR(result.ambient_intensity[c], a * m.emission[c] / (1 - a),
                  ambient == std::string("analytic") ? 1e-6 : 4.5 * 0.01)  // light-shot: see LightShooting
          << ambient;
      // The light-shot IA's own error (shared by every pixel) enters times a^2 (R(P) W).
      const double ia_error = ambient == std::string("analytic") ? 0.0 : a * a * 0.01;
      const auto [mean, error] = mean_and_error(result.image.layers[0], c);
      EXPECT_NEAR(mean, expected, 4.5 * (error + ia_error) + 1e-4) << ambient << " channel " << c;
    }
  }
}

TEST(Render, FinalIsDirectPlusIndirectPlusSpecularAndIndirectIsRTimesIATimesW) {
  const Scene scene = load_scene("builtin:cornell-box");
  EmbreeDevice device;
  const RayScene rs(device, scene);
  RenderSettings r = small("obscurance", 0);
  r.spp = 1;  // per-sample AOVs: the product relation holds exactly only without averaging
  ObscuranceSettings obs;
  obs.ambient = "analytic";  // one IA for every pixel
  const RenderResult result = render_image(rs, *scene.camera, r, obs, nullptr);
  const Image& im = result.image;
  const AmbientTerm ambient = resolve_ambient(scene, obs);
  ASSERT_EQ(im.layers.size(), 6u);
  for (size_t i = 0; i < im.pixel_count(); ++i) {
    const Rgb f = im.layers[0].pixels[i], w = im.layers[1].pixels[i], kd = im.layers[2].pixels[i],
              direct = im.layers[3].pixels[i], indirect = im.layers[4].pixels[i], spec = im.layers[5].pixels[i];
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(f[c], direct[c] + indirect[c] + spec[c], 1e-4 * (1 + f[c]));
      EXPECT_NEAR(indirect[c], kd[c] * ambient.ambient_intensity[c] * w[c], 1e-5 * (1 + indirect[c]));
    }
  }
}

// pbrt's ambientocclusion between two parallel planes a distance h apart: a cosine ray from the
// floor escapes maxdistance d unhit when cos^2(theta) < (h/d)^2, so AO = (h/d)^2 everywhere.
TEST(AoIntegrator, MatchesTheClosedFormBetweenParallelPlanes) {
  const float h = 0.5f, d = 0.8f;
  Scene scene = testing::plane_above(h, Rgb(0.5f));
  scene.objects.push_back({"floor", make_quad({-100, 0, -100}, {0, 0, 200}, {200, 0, 0}), 0});
  Camera camera;
  camera.position = {0, 0.25f, 0};
  camera.look_at = {0.1f, 0, 0};
  camera.fov_degrees = 30;
  EmbreeDevice device;
  const RayScene rs(device, scene);
  RenderSettings r = small("ao", 0);
  r.ao_distance = d;
  ObscuranceSettings obs;
  obs.rays = 16;
  const RenderResult result = render_image(rs, camera, r, obs, nullptr);
  const auto [mean, error] = mean_and_error(result.image.layers[0], 0);
  EXPECT_NEAR(mean, (h / d) * (h / d), 4.5 * error);
  EXPECT_LT(error, 0.01);
}

// The ao integrator traces a batch's camera rays as one coherent stream and its AO rays as Embree
// ray packets (accel/ray_stream.h). Its image must be the one single rays give, recomputed here
// the plain way: per sample the pixel sampler's jitter, one camera ray, and at its hit every AO
// ray of the sampler's set traced alone with RayScene::occluded. Packets answer as single rays,
// so pixels agree exactly; a lost, doubled or misattributed ray, a wrong origin or direction
// would change most of them (one ray moves a pixel by 1 / (spp x rays)).
TEST(AoIntegrator, StreamsGiveTheSingleRayImage) {
  const Scene scene = load_scene("builtin:kitchen-vase");  // thousands of triangles, open and closed views
  EmbreeDevice device;
  const RayScene rs(device, scene);
  RenderSettings r = small("ao", 0);
  r.ao_distance = 0.5f;
  ObscuranceSettings obs;
  obs.rays = 16;
  const RenderResult result = render_image(rs, *scene.camera, r, obs, nullptr);
  const auto pixel_sampler = make_sampler(r.sampler, r.spp, r.seed);
  const auto ao_sampler = make_sampler(r.sampler, obs.rays, mix64(r.seed + 1));
  const PinholeCamera camera(*scene.camera, r.width, r.height);
  size_t differing = 0;
  double sum = 0;
  for (uint32_t y = 0; y < r.height; ++y)
    for (uint32_t x = 0; x < r.width; ++x) {
      const uint64_t pixel = uint64_t(y) * r.width + x;
      uint32_t open = 0;
      for (uint32_t s = 0; s < r.spp; ++s) {
        const Vec2 jitter = pixel_sampler->get_2d(pixel, s, Dim::PixelFilter);
        const Ray ray = camera.generate(x + jitter.x, y + jitter.y);
        Hit hit;
        if (!rs.intersect(ray, &hit)) continue;
        const SurfacePoint sp = rs.surface(ray, hit);
        const Frame frame(sp.shading_normal);
        for (uint32_t k = 0; k < obs.rays; ++k) {
          const Vec2 u = ao_sampler->get_2d(hash_combine(pixel, s), k, Dim::Obscurance);
          open += !rs.occluded(spawn_ray(sp.position, sp.geometric_normal, frame.to_world(cosine_hemisphere(u)),
                                         r.ao_distance));
        }
      }
      // The renderer sums open / rays per sample and divides by spp: equal up to float rounding.
      const float got = result.image.layers[0].pixels[pixel].r;
      sum += got;
      differing += std::fabs(got - float(open) / (r.spp * obs.rays)) > 1e-6f;
    }
  EXPECT_EQ(differing, 0u);
  const double mean = sum / (r.width * r.height);
  EXPECT_GT(mean, 0.05);  // the view shows both open and occluded surfaces
  EXPECT_LT(mean, 0.95);
}

TEST(Render, CancelStopsWithCancelled) {
  const Scene scene = load_scene("builtin:cornell-box");
  EmbreeDevice device;
  const RayScene rs(device, scene);
  Progress progress;
  progress.cancel = true;
  EXPECT_THROW(render_image(rs, *scene.camera, small("obscurance", 0), {}, &progress), Cancelled);
}

}  // namespace
}  // namespace obscura
