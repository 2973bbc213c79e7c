// Reprojection (render/reprojection.h): a point lands in the pixel a hand computation gives,
// points behind the eye or outside the image are refused, a wall between a hit and the other eye
// hides it, and every camera ray's hit projects back to where the ray was generated.
#include <gtest/gtest.h>

#include <cmath>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "geometry/primitives.h"
#include "render/pinhole_camera.h"
#include "render/reprojection.h"
#include "sampling/hash.h"
#include "scene/scene_loader.h"

namespace obscura {
namespace {

// Eye at the origin looking down -z, up +y, 90 degrees across the shorter side (100 pixels) of a
// 200 x 100 image: tan(45) = 1, so one pixel is 2 / 100 = 0.02 units at unit depth; right is
// cross(-z, +y) = +x and down is -y.
Camera looking_down_minus_z() {
  Camera c;
  c.position = {0, 0, 0};
  c.look_at = {0, 0, -1};
  c.up = {0, 1, 0};
  c.fov_degrees = 90;
  return c;
}

TEST(Reprojection, KnownPointLandsInTheHandComputedPixel) {
  const CameraProjection camera(looking_down_minus_z(), 200, 100);
  // (0.5, 0.25, -1): x = 100 + 0.5 / 0.02 = 125, y = 50 - 0.25 / 0.02 = 37.5.
  const std::optional<Vec2> a = camera.project({0.5f, 0.25f, -1});
  ASSERT_TRUE(a);
  EXPECT_NEAR(a->x, 125.0f, 1e-3f);
  EXPECT_NEAR(a->y, 37.5f, 1e-3f);
  EXPECT_EQ(camera.pixel_of({0.5f, 0.25f, -1}), std::optional<uint32_t>(37 * 200 + 125));
  // Twice as far, half the offset: x = 100 + 0.25 / 0.02 = 112.5, y = 50 - 0.125 / 0.02 = 43.75.
  const std::optional<Vec2> b = camera.project({0.5f, 0.25f, -2});
  ASSERT_TRUE(b);
  EXPECT_NEAR(b->x, 112.5f, 1e-3f);
  EXPECT_NEAR(b->y, 43.75f, 1e-3f);
  EXPECT_EQ(camera.pixel_of({0.5f, 0.25f, -2}), std::optional<uint32_t>(43 * 200 + 112));
}

TEST(Reprojection, PointsBehindTheEyeOrOutsideTheImageAreRefused) {
  const CameraProjection camera(looking_down_minus_z(), 200, 100);
  EXPECT_FALSE(camera.project({0, 0, 1}));    // behind
  EXPECT_FALSE(camera.project({0.1f, 0, 0}));  // in the eye's plane
  EXPECT_FALSE(camera.pixel_of({0, 0, 1}));
  // x = 100 + 3 / 0.02 = 250 > 200: projects, but outside.
  const std::optional<Vec2> right = camera.project({3, 0, -1});
  ASSERT_TRUE(right);
  EXPECT_NEAR(right->x, 250.0f, 1e-2f);
  EXPECT_FALSE(camera.pixel_of({3, 0, -1}));
  EXPECT_FALSE(camera.pixel_of({0, 1.2f, -1}));   // y = 50 - 60 < 0
  EXPECT_FALSE(camera.pixel_of({-2.1f, 0, -1}));  // x = 100 - 105 < 0
  // The last pixel's far edges are outside: x = 100 + 2 / 0.02 = 200 exactly.
  EXPECT_TRUE(camera.pixel_of({1.99f, 0, -1}));
  EXPECT_FALSE(camera.pixel_of({2.01f, 0, -1}));
}

// A floor at y = 0 facing up and, at z = -1, a wall from y = 0 to 3 facing +z.
Scene floor_and_wall() {
  Scene s;
  s.source = "test:floor-and-wall";
  Material m;
  m.name = "grey";
  const uint32_t mat = s.add_material(m);
  s.objects.push_back({"floor", make_quad({-5, 0, -5}, {0, 0, 10}, {10, 0, 0}), mat});  // cross(+z, +x) = +y
  s.objects.push_back({"wall", make_quad({-5, 0, -1}, {10, 0, 0}, {0, 3, 0}), mat});    // cross(+x, +y) = +z
  return s;
}

Camera eye_looking_at(Vec3 eye, Vec3 target) {
  Camera c;
  c.position = eye;
  c.look_at = target;
  c.up = {0, 1, 0};
  c.fov_degrees = 60;
  return c;
}

TEST(Reprojection, OccludedAndBackFacingReprojectionsAreRejected) {
  EmbreeDevice device;
  const Scene scene = floor_and_wall();
  const RayScene rs(device, scene);
  const Vec3 p{0, 0, 0}, up{0, 1, 0};
  // In front of the wall, the eye at (0, 1, 2) sees the floor point; behind it, (0, 1, -2) does not.
  EXPECT_TRUE(eye_sees(rs, p, up, {0, 1, 2}));
  EXPECT_FALSE(eye_sees(rs, p, up, {0, 1, -2}));
  EXPECT_FALSE(eye_sees(rs, p, up, {0, -1, 2}));  // under the floor: its other side
  uint64_t rays = 0;
  const CameraProjection front(eye_looking_at({0, 1, 2}, p), 64, 48), back(eye_looking_at({0, 1, -2}, p), 64, 48),
      below(eye_looking_at({0, -1, 2}, p), 64, 48);
  // The point is at the centre of each image, so only visibility decides.
  EXPECT_EQ(front.pixel_of(p), std::optional<uint32_t>(24 * 64 + 32));
  EXPECT_EQ(back.pixel_of(p), std::optional<uint32_t>(24 * 64 + 32));
  EXPECT_EQ(reproject(rs, front, p, up, rays), std::optional<uint32_t>(24 * 64 + 32));
  EXPECT_EQ(rays, 1u);
  EXPECT_FALSE(reproject(rs, back, p, up, rays));
  EXPECT_EQ(rays, 2u);
  EXPECT_FALSE(reproject(rs, below, p, up, rays));
  EXPECT_EQ(rays, 2u);  // refused by the side test, no ray
}

TEST(Reprojection, CameraRayHitsProjectBackToTheirPixel) {
  EmbreeDevice device;
  const Scene scene = load_scene("builtin:cornell-box");
  const RayScene rs(device, scene);
  const uint32_t width = 64, height = 48;
  const PinholeCamera pinhole(*scene.camera, width, height);
  const CameraProjection projection(*scene.camera, width, height);
  int hits = 0;
  for (uint32_t y = 0; y < height; y += 3) {
    for (uint32_t x = 0; x < width; x += 3) {
      // Jitter away from the pixel's edges, where rounding could tip the point into a neighbour.
      const uint64_t pixel = uint64_t(y) * width + x;
      const float jx = 0.05f + 0.9f * hash_to_float(hash_combine(pixel, 1)),
                  jy = 0.05f + 0.9f * hash_to_float(hash_combine(pixel, 2));
      const Ray ray = pinhole.generate(x + jx, y + jy);
      Hit hit;
      if (!rs.intersect(ray, &hit)) continue;
      const SurfacePoint sp = rs.surface(ray, hit);
      ++hits;
      const std::optional<Vec2> xy = projection.project(sp.position);
      ASSERT_TRUE(xy);
      EXPECT_NEAR(xy->x, x + jx, 2e-3f) << x << "," << y;
      EXPECT_NEAR(xy->y, y + jy, 2e-3f) << x << "," << y;
      uint64_t rays = 0;
      EXPECT_EQ(reproject(rs, projection, sp.position, sp.geometric_normal, rays), std::optional<uint32_t>(pixel))
          << x << "," << y;
    }
  }
  EXPECT_GT(hits, 200);  // of 22 x 16 pixels tried: the box fills most of the 4:3 view
}

}  // namespace
}  // namespace obscura
