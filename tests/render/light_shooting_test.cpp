// Light shooting (dissertation 4.6) against closed forms, and the VPLs of --expand-direct (4.4).
#include <gtest/gtest.h>

#include <cmath>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "render/light_shooting.h"
#include "render/render_job.h"
#include "scene/builtin_scenes.h"

namespace obscura {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Inside a closed sphere of reflectance 0.5 emitting 1 everywhere, every path stays inside: the
// light-shot IA is Phi / (A (1 - R)) = 2, as eq. 4.2's, and Rave is 0.5 exactly.
TEST(LightShooting, ClosedFurnaceMatchesTheAnalyticTerm) {
  const Scene s = *make_builtin_scene("furnace");
  EmbreeDevice device;
  const RayScene rs(device, s);
  const LightShotAmbient shot = shoot_from_lights(rs, 20000, 3, 16);
  ASSERT_TRUE(shot.valid());
  // Area reached counts the triangles some path hit: a few tiny ones at the poles may be missed.
  EXPECT_GT(shot.area_reached, 0.99 * shot.total_area);
  EXPECT_LE(shot.area_reached, shot.total_area * (1 + 1e-9));
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(shot.average_reflectivity[c], 0.5, 1e-6);
    // Paths last 1 + Geometric(1/2) bounces with Russian roulette: IA per path has variance 2 (x
    // 1/A^2), so with 20000 paths the standard error of IA is sqrt(2 / 20000) * 2 / 1 = 0.02.
    EXPECT_NEAR(shot.ambient_intensity[c], 2.0, 4.5 * 0.02);
    EXPECT_NEAR(shot.ambient_intensity_no_color_bleeding[c], 1.0, 4.5 * 0.01);
    // Without the first hits (the direct light, which --expand-direct's VPLs reflect): the later
    // hits of a path number n with probability 2^-(n+1), mean 1 and variance 2, so IA = R / (1 - R) = 1 with standard
    // error sqrt(2 / 20000) = 0.01; and Rave x the analytic split says the same.
    EXPECT_NEAR(shot.later_ambient_intensity[c], 1.0, 4.5 * 0.01);
    EXPECT_NEAR(shot.later_ambient_intensity_no_color_bleeding[c], 0.5, 4.5 * 0.005);
    EXPECT_NEAR(shot.later_average_reflectivity[c], 0.5, 1e-6);
    EXPECT_NEAR(ambient_intensity_after_first_bounce(Rgb(0.5f), Rgb(2.0f))[c], 1.0, 1e-6);
  }
  EXPECT_EQ(shot.vpls.size(), 16u);
}

// The open plane (20 x 20, R = 0.5) under a directional light of irradiance 1: light reflected
// once escapes, so IA = E A / pi / A = 1 / pi, where eq. 4.2 assumes an enclosure and gives 2 / pi.
TEST(LightShooting, OpenPlaneLosesTheReflectedLight) {
  const Scene s = *make_builtin_scene("open-plane");
  EmbreeDevice device;
  const RayScene rs(device, s);
  const LightShotAmbient shot = shoot_from_lights(rs, 100000, 1, 0);
  ASSERT_TRUE(shot.valid());
  EXPECT_NEAR(shot.area_reached, 400.0, 1e-3);
  // Hit or miss of the plane from a disk of radius r: p = 400 / (pi r^2), relative standard
  // error sqrt((1 - p) / (p K)) < 0.3 %.
  EXPECT_NEAR(shot.ambient_intensity.r, 1 / kPi, 4.5 * 0.003 / kPi);
  EXPECT_NEAR(shot.average_reflectivity.r, 0.5, 1e-6);
  EXPECT_TRUE(shot.vpls.empty());
}

// Same seed, same numbers; another seed, other numbers.
TEST(LightShooting, DeterministicBySeed) {
  const Scene s = *make_builtin_scene("cornell-box");
  EmbreeDevice device;
  const RayScene rs(device, s);
  const LightShotAmbient a = shoot_from_lights(rs, 5000, 7, 8), b = shoot_from_lights(rs, 5000, 7, 8),
                         c = shoot_from_lights(rs, 5000, 8, 8);
  EXPECT_EQ(a.ambient_intensity, b.ambient_intensity);
  EXPECT_NE(a.ambient_intensity, c.ambient_intensity);
  // The open box loses light through its front: less than the closed-room formula.
  const AmbientTerm analytic = compute_ambient(s, true);
  EXPECT_LT(a.ambient_intensity.r, 0.8f * analytic.ambient_intensity.r);
}

// The aimed lamp lights mostly the red wall: the light sees a red Rave, and the VPLs are red.
TEST(LightShooting, AimedLampSeesTheRedWall) {
  const Scene s = *make_builtin_scene("cornell-aimed");
  EmbreeDevice device;
  const RayScene rs(device, s);
  const LightShotAmbient shot = shoot_from_lights(rs, 20000, 0, 256);
  EXPECT_GT(shot.average_reflectivity.r, 3 * shot.average_reflectivity.g);
  Rgb vpl_power(0.0f);
  for (const VirtualPointLight& v : shot.vpls) vpl_power += v.power;
  EXPECT_GT(vpl_power.r, 3 * vpl_power.g);
}

}  // namespace
}  // namespace obscura
