// Light shooting (dissertation 4.6) against closed forms, and the VPLs of --expand-direct (4.4).
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <memory>
#include <vector>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "render/ambient_term.h"
#include "render/light_shooting.h"
#include "render/render_job.h"
#include "scene/builtin_scenes.h"

namespace obscura {
namespace {

// Inside a closed sphere of reflectance 0.5 emitting 1 everywhere, every path stays inside: Rave
// is 0.5 exactly, over every hit and over the later ones, and a path's arrivals number 1 +
// Geometric(1/2) (Russian roulette by R), each carrying the emitted power.
TEST(LightShooting, ClosedFurnaceArrivals) {
  const Scene s = *make_builtin_scene("furnace");
  EmbreeDevice device;
  const RayScene rs(device, s);
  uint64_t arrivals = 0, first = 0;
  uint32_t last_path = 0;
  bool in_order = true;
  const LightShotAmbient shot = shoot_from_lights(rs, 20000, 3, 16, [&](const PhotonArrival* a, size_t n) {
    for (size_t i = 0; i < n; ++i) {
      in_order = in_order && a[i].path >= last_path;
      last_path = a[i].path;
      ++arrivals;
      first += a[i].bounce == 1;
    }
  });
  ASSERT_TRUE(shot.valid());
  EXPECT_TRUE(in_order);
  EXPECT_EQ(arrivals, shot.hits);
  EXPECT_EQ(first, 20000u);  // every path starts inside and hits the sphere
  // Mean arrivals per path 2, variance 2: standard error sqrt(2 / 20000) = 0.01.
  EXPECT_NEAR(double(arrivals) / 20000, 2.0, 4.5 * 0.01);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(shot.average_reflectivity[c], 0.5, 1e-6);
    EXPECT_NEAR(shot.later_average_reflectivity[c], 0.5, 1e-6);
  }
  EXPECT_NEAR(ambient_intensity_after_first_bounce(Rgb(0.5f), Rgb(2.0f)).r, 1.0, 1e-6);
  EXPECT_EQ(shot.vpls.size(), 16u);
}

// The open plane (20 x 20, R = 0.5) under a directional light of irradiance 1: light reflected
// once escapes and nothing receives it, so the light-shot IA is 0: no indirect light at all,
// where eq. 4.2 assumes an enclosure and gives 2 / pi.
TEST(LightShooting, OpenPlaneHasNoIndirectLight) {
  const Scene s = *make_builtin_scene("open-plane");
  EmbreeDevice device;
  const RayScene rs(device, s);
  ObscuranceSettings o;
  o.ambient = "lightshot";
  o.lightshot_paths = 20000;
  std::optional<LightShotAmbient> shot;
  std::shared_ptr<const AmbientField> field;
  const AmbientTerm a = resolve_ambient(rs, o, 1, &shot, &field);
  ASSERT_TRUE(shot && shot->valid() && field);
  EXPECT_EQ(a.source, AmbientSource::kLightShot);
  EXPECT_EQ(a.ambient_intensity, Rgb(0.0f));
  EXPECT_EQ(field->arrivals(), 0u);
  EXPECT_NEAR(shot->average_reflectivity.r, 0.5, 1e-6);
  EXPECT_TRUE(shot->vpls.empty());
  EXPECT_GT(compute_ambient(s, true).ambient_intensity.r, 0.5f);
}

// Same seed, same numbers on any thread count; another seed, other numbers.
TEST(LightShooting, DeterministicBySeedOnAnyThreadCount) {
  const Scene s = *make_builtin_scene("cornell-box");
  EmbreeDevice device;
  const RayScene rs(device, s);
  auto shoot = [&](uint64_t seed, int threads) {
    std::vector<float> powers;
    LightShotAmbient shot;
    tbb::task_arena(threads).execute([&] {
      shot = shoot_from_lights(rs, 20000, seed, 8, [&](const PhotonArrival* a, size_t n) {
        for (size_t i = 0; i < n; ++i) powers.push_back(a[i].power.r + a[i].position.x);
      });
    });
    return std::make_pair(shot.average_reflectivity, powers);
  };
  const auto a = shoot(7, 1), b = shoot(7, 2), c = shoot(8, 2);
  EXPECT_EQ(a.first, b.first);
  EXPECT_TRUE(a.second == b.second);
  EXPECT_NE(a.first, c.first);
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
