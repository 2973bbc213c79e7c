// The path tracer on the glossy lobe against closed forms: a glossy plane under a point light (next
// event estimation only: L = I ks (e + 2) / (2 pi) cos^e(alpha) cos(theta_i) / d^2) and under a
// small area light (light sampling and lobe sampling combined by MIS, against a quadrature of the
// light's area), both averaged over the pixel's footprint as the box filter does. The error is
// the spread over independent seeds.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "geometry/phong_lobe.h"
#include "geometry/primitives.h"
#include "render/pinhole_camera.h"
#include "render/render_job.h"
#include "support/analytic_scenes.h"

namespace obscura {
namespace {

constexpr float kExponent = 20;
const Rgb kKs{0.8f, 0.6f, 0.4f};
constexpr uint32_t kSide = 9;  // pixels of the test image; the middle one is compared

Camera test_camera() {
  Camera c;
  c.position = {-0.6f, 0.9f, 0.05f};
  c.look_at = {0.05f, 0, 0};
  c.fov_degrees = 6;
  return c;
}

RenderSettings settings(uint64_t seed) {
  RenderSettings r;
  r.integrator = "pathtrace";
  r.width = r.height = kSide;
  r.spp = 64;
  r.seed = seed;
  return r;
}

// The middle pixel's radiance, averaged over a sub-pixel grid: `radiance(x, wo)` at the plane
// point x seen along -wo.
template <typename Radiance>
double pixel_mean(const Camera& camera, int channel, const Radiance& radiance) {
  const PinholeCamera pinhole(camera, kSide, kSide);
  constexpr int kGrid = 24;
  double sum = 0;
  for (int i = 0; i < kGrid; ++i) {
    for (int j = 0; j < kGrid; ++j) {
      const Ray ray = pinhole.generate(kSide / 2 + (j + 0.5f) / kGrid, kSide / 2 + (i + 0.5f) / kGrid);
      const float t = -ray.origin.y / ray.direction.y;
      sum += radiance(ray.origin + ray.direction * t, -ray.direction, channel);
    }
  }
  return sum / (kGrid * kGrid);
}

// Mean and standard error of the middle pixel over `seeds` renders.
std::pair<double, double> rendered(const Scene& scene, int channel, int seeds) {
  EmbreeDevice device;
  const RayScene rs(device, scene);
  double sum = 0, sum2 = 0;
  for (int s = 0; s < seeds; ++s) {
    const RenderResult r = render_image(rs, *scene.camera, settings(100 + s), {}, nullptr);
    const double v = r.image.at(0, kSide / 2, kSide / 2)[channel];
    sum += v, sum2 += v * v;
  }
  const double mean = sum / seeds;
  return {mean, std::sqrt(std::max(0.0, sum2 / seeds - mean * mean) / (seeds - 1))};
}

TEST(GlossyRender, PlaneUnderAPointLightMatchesTheClosedForm) {
  Scene scene = testing::glossy_plane(kKs, kExponent);
  const Vec3 light{0.5f, 0.8f, -0.05f};
  scene.point_lights.push_back({light, Rgb(2.0f), "lamp"});
  scene.camera = test_camera();
  const PhongLobe lobe(kExponent);
  const Vec3 n{0, 1, 0};
  for (int c = 0; c < 3; ++c) {
    const double expected = pixel_mean(*scene.camera, c, [&](Vec3 x, Vec3 wo, int channel) {
      const Vec3 d = light - x;
      const float d2 = dot(d, d);
      const Vec3 wi = d / std::sqrt(d2);
      return 2.0 * kKs[channel] * lobe.eval(wo, wi, n) * dot(wi, n) / d2;
    });
    const auto [mean, error] = rendered(scene, c, 6);
    ASSERT_GT(expected, 0.05) << "the highlight is in the pixel";
    EXPECT_NEAR(mean, expected, 4.5 * error + 1e-4 * expected) << "channel " << c;
  }
}

TEST(GlossyRender, PlaneUnderAnAreaLightMatchesQuadrature) {
  Scene scene = testing::glossy_plane(kKs, kExponent);
  Material lamp;
  lamp.name = "lamp";
  lamp.color = Rgb(0.0f);
  lamp.emission = Rgb(3.0f);
  const uint32_t lm = scene.add_material(lamp);
  // 0.2 x 0.2 at y = 0.8, facing down: cross(+x, +z) = -y.
  const Vec3 corner{0.4f, 0.8f, -0.15f}, e1{0.2f, 0, 0}, e2{0, 0, 0.2f};
  scene.objects.push_back({"lamp", make_quad(corner, e1, e2), lm});
  scene.camera = test_camera();
  const PhongLobe lobe(kExponent);
  const Vec3 n{0, 1, 0};
  constexpr int kQuad = 48;
  const double area = 0.04;
  for (int c = 0; c < 3; ++c) {
    const double expected = pixel_mean(*scene.camera, c, [&](Vec3 x, Vec3 wo, int channel) {
      double sum = 0;
      for (int i = 0; i < kQuad; ++i) {
        for (int j = 0; j < kQuad; ++j) {
          const Vec3 y = corner + e1 * ((i + 0.5f) / kQuad) + e2 * ((j + 0.5f) / kQuad);
          const Vec3 d = y - x;
          const float d2 = dot(d, d);
          const Vec3 wi = d / std::sqrt(d2);
          sum += lobe.eval(wo, wi, n) * dot(wi, n) * wi.y / d2;  // cos at the lamp: -dot(wi, -y)
        }
      }
      return 3.0 * kKs[channel] * sum * area / (kQuad * kQuad);
    });
    const auto [mean, error] = rendered(scene, c, 8);
    ASSERT_GT(expected, 0.05) << "the lamp's highlight is in the pixel";
    EXPECT_NEAR(mean, expected, 4.5 * error + 1e-4 * expected) << "channel " << c;
    EXPECT_LT(error, 0.05 * expected) << "too noisy to tell";
  }
}

}  // namespace
}  // namespace obscura
