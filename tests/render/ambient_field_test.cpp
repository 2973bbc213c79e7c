// The measured ambient terms (render/ambient_field.h): the light-shot IA as a property of the
// surfaces (independent of their tessellation, converging as 1 / sqrt(paths) with an honest
// standard error) and the local IA against closed forms and the light's direction.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "obscurance/ambient.h"
#include "render/ambient_field.h"
#include "render/ambient_term.h"
#include "scene/builtin_scenes.h"
#include "scene/scene_loader.h"

namespace obscura {
namespace {

// Each triangle as 40: four by its edge midpoints, each of those a fan of ten slivers from its
// first corner to its opposite edge cut in ten (long thin triangles, the hardest case for a
// per-triangle "area reached").
TriangleMesh subdivide_40x(const TriangleMesh& in) {
  TriangleMesh out;
  auto add = [&](Vec3 a, Vec3 b, Vec3 c) {
    const uint32_t base = uint32_t(out.positions.size());
    out.positions.insert(out.positions.end(), {a, b, c});
    out.indices.insert(out.indices.end(), {base, base + 1, base + 2});
  };
  for (size_t t = 0; t < in.triangle_count(); ++t) {
    const Vec3 a = in.positions[in.indices[3 * t]], b = in.positions[in.indices[3 * t + 1]],
               c = in.positions[in.indices[3 * t + 2]];
    const Vec3 ab = (a + b) * 0.5f, bc = (b + c) * 0.5f, ca = (c + a) * 0.5f;
    for (const auto& q : {std::array<Vec3, 3>{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}})
      for (int i = 0; i < 10; ++i)
        add(q[0], q[1] + (q[2] - q[1]) * (i / 10.0f), q[1] + (q[2] - q[1]) * ((i + 1) / 10.0f));
  }
  return out;
}

Scene subdivided_cornell_box() {
  Scene s = *make_builtin_scene("cornell-box");
  for (SceneObject& o : s.objects) o.mesh = subdivide_40x(o.mesh);
  return s;
}

struct Measured {
  AmbientTerm term;
  std::shared_ptr<const AmbientField> field;
};

Measured measure(const RayScene& scene, ObscuranceSettings o, uint64_t seed) {
  Measured m;
  std::optional<LightShotAmbient> shot;
  m.term = resolve_ambient(scene, o, seed, &shot, &m.field);
  return m;
}

ObscuranceSettings shot_settings(const std::string& mode, uint32_t paths, bool color_bleeding) {
  ObscuranceSettings o;
  o.ambient = mode;
  o.lightshot_paths = paths;
  o.color_bleeding = color_bleeding;
  return o;
}

// The Cornell box and its copy with 40x the triangles (1,280, slivers included): the light-shot IA
// is a property of the surfaces, so the two agree within their standard errors, both modes.
TEST(AmbientField, LightShotIaDoesNotDependOnTessellation) {
  const Scene coarse = *make_builtin_scene("cornell-box");
  const Scene fine = subdivided_cornell_box();
  ASSERT_EQ(fine.triangle_count(), 40 * coarse.triangle_count());
  EmbreeDevice device;
  const RayScene a(device, coarse), b(device, fine);
  for (bool cb : {true, false}) {
    const Measured ma = measure(a, shot_settings("lightshot", 100000, cb), 1);
    const Measured mb = measure(b, shot_settings("lightshot", 100000, cb), 1);
    for (int c = 0; c < 3; ++c) {
      const double ia = ma.term.ambient_intensity[c], ib = mb.term.ambient_intensity[c];
      const double se = std::hypot(ma.field->global_error()[c], mb.field->global_error()[c]);
      ASSERT_GT(se, 0);
      EXPECT_LT(std::abs(ia - ib), 4 * se) << "channel " << c << (cb ? " with" : " without") << " colour bleeding: "
                                           << ia << " vs " << ib;
      EXPECT_LT(se / ia, 0.02);  // and the estimate is sharp enough for the comparison to mean something
    }
    // The area reached is measured the same way: all of the box's inside, none of its outside.
    EXPECT_NEAR(ma.field->area_reached(), mb.field->area_reached(),
                4 * std::hypot(ma.field->area_reached_error(), mb.field->area_reached_error()) + 1e-9);
  }
}

// The standard error halves with 4x paths, and it is honest: estimates with independent seeds
// scatter around a sharp reference as their reported errors say (chi-square of the z-scores).
TEST(AmbientField, LightShotErrorHalvesWithFourTimesThePathsAndIsHonest) {
  const Scene s = *make_builtin_scene("cornell-box");
  EmbreeDevice device;
  const RayScene rs(device, s);
  const Measured reference = measure(rs, shot_settings("lightshot", 1600000, true), 999);
  const double ref = reference.term.ambient_intensity.r, ref_se = reference.field->global_error().r;
  double chi2[2] = {0, 0}, mean_se[2] = {0, 0};
  const int seeds = 12;
  for (int level = 0; level < 2; ++level) {
    const uint32_t paths = level == 0 ? 10000 : 40000;
    for (int seed = 0; seed < seeds; ++seed) {
      const Measured m = measure(rs, shot_settings("lightshot", paths, true), 100 + seed + 1000 * level);
      const double se = m.field->global_error().r;
      const double z = (m.term.ambient_intensity.r - ref) / std::hypot(se, ref_se);
      chi2[level] += z * z;
      mean_se[level] += se / seeds;
    }
  }
  EXPECT_NEAR(mean_se[1] / mean_se[0], 0.5, 0.05);
  // chi-square with 12 degrees of freedom: 99.9 % of draws between 3.07 and 32.9.
  for (int level = 0; level < 2; ++level) {
    EXPECT_GT(chi2[level], 3.07) << "errors overstated, level " << level;
    EXPECT_LT(chi2[level], 32.9) << "errors understated, level " << level;
  }
}

// Inside a closed sphere of reflectance 0.5 emitting 1 everywhere, the indirect light everywhere
// is R B = 0.5 x 2 = 1, the same at every point and orientation. With dmax small against the
// sphere, W is 1 without colour bleeding and Rave = 0.5 with it, so the local IA must equal the
// analytic eq. 3.3 (1) and eq. 4.2 (2) at every point.
TEST(AmbientField, ClosedFurnaceLocalIaIsTheAnalyticOne) {
  const Scene s = *make_builtin_scene("furnace");
  EmbreeDevice device;
  const RayScene rs(device, s);
  for (bool cb : {true, false}) {
    ObscuranceSettings o = shot_settings("local", 400000, cb);
    o.dmax = 0.05f;  // W = 1 - (chords shorter than dmax: cos(theta) < 0.025) = 0.9994
    o.ambient_cells = 8;
    const Measured m = measure(rs, o, 3);
    ASSERT_EQ(m.term.source, AmbientSource::kLocal);
    const AmbientTerm analytic = compute_ambient(s, cb);
    const double want = analytic.ambient_intensity.r, w_mean = cb ? 0.5 * 0.9994 : 0.9994;
    ASSERT_NEAR(want, cb ? 2.0 : 1.0, 1e-3);
    const double err = m.field->local_error();
    ASSERT_GT(err, 0);
    ASSERT_LT(err, 0.05);
    double worst = 0, mean = 0;
    const int n = 400;
    for (int i = 0; i < n; ++i) {
      // A spiral of points over the sphere, each with its inward normal.
      const double z = 1 - (2.0 * i + 1) / n, r = std::sqrt(1 - z * z), phi = 2.399963 * i;
      const Vec3 p(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z));
      const double ia = m.field->at(p * 0.999f, -p).r;
      worst = std::max(worst, std::abs(ia * w_mean / (want * (cb ? 0.5 : 1.0)) - 1));
      mean += ia / n;
    }
    // Every point within 5x a single cell's relative error (interpolation averages several
    // cells, so this bounds the noise loosely but a bias of that size would show), the mean
    // within the light-shot IA's own error.
    EXPECT_LT(worst, 5 * err) << (cb ? "with" : "without") << " colour bleeding";
    EXPECT_NEAR(m.term.ambient_intensity.r * w_mean / (cb ? 0.5 : 1.0), want, 4 * m.field->global_error().r + 1e-3 * want);
    EXPECT_NEAR(mean * w_mean / (cb ? 0.5 : 1.0), want, 0.02 * want);
  }
}

// The Cornell box is open at its front (z = 0): light leaves there, so the local IA on the floor
// falls from the back wall towards the opening, beyond the cells' noise.
TEST(AmbientField, OpenSceneLocalIaFallsTowardsTheOpening) {
  const Scene s = *make_builtin_scene("cornell-box");
  EmbreeDevice device;
  const RayScene rs(device, s);
  const Measured m = measure(rs, shot_settings("local", 400000, false), 5);
  const Vec3 up(0, 1, 0);
  double back = 0, front = 0;
  for (float x : {0.15f, 0.2f, 0.35f, 0.4f}) {  // beside the blocks, on the floor
    back += m.field->at({x, 0.0f, 0.53f}, up).g;
    front += m.field->at({x, 0.0f, 0.03f}, up).g;
  }
  EXPECT_LT(front, back * (1 - 5 * m.field->local_error())) << front << " vs " << back;
  // The ceiling near the opening sees less reflected light than the ceiling at the back, too.
  const Vec3 down(0, -1, 0);
  EXPECT_LT(m.field->at({0.28f, 0.548f, 0.03f}, down).g, m.field->at({0.28f, 0.548f, 0.53f}, down).g);
}

// The aimed lamp lights mostly the red wall: the local IA near the red wall is redder than near
// the green wall, and redder than the light-shot IA.
TEST(AmbientField, LightAimedAtTheRedWallMakesItsLocalIaRedder) {
  const Scene s = load_scene("builtin:cornell-aimed");
  EmbreeDevice device;
  const RayScene rs(device, s);
  const Measured m = measure(rs, shot_settings("local", 400000, false), 7);
  auto redness = [](Rgb c) { return c.r / std::max(c.g, 1e-9f); };
  // The floor beside each wall, and each wall itself (normals into the box).
  const Rgb near_red = m.field->at({0.52f, 0.0f, 0.3f}, {0, 1, 0});
  const Rgb near_green = m.field->at({0.04f, 0.0f, 0.3f}, {0, 1, 0});
  const Rgb green_wall = m.field->at({0.0f, 0.3f, 0.3f}, {1, 0, 0});
  const double margin = 1 + 5 * m.field->local_error();
  EXPECT_GT(redness(near_red), margin * redness(near_green));
  EXPECT_GT(redness(near_red), margin * redness(m.term.ambient_intensity));
  // The green wall faces the red one, which is lit: its IA is red too, unlike the global mean
  // of a box whose light is mostly white.
  EXPECT_GT(redness(green_wall), 1.0);
}

// Same seed, same field on any thread count (arrivals merged in path order, samples in order).
TEST(AmbientField, DeterministicBySeed) {
  const Scene s = *make_builtin_scene("cornell-box");
  EmbreeDevice device;
  const RayScene rs(device, s);
  const Measured a = measure(rs, shot_settings("local", 20000, true), 9), b = measure(rs, shot_settings("local", 20000, true), 9),
                 c = measure(rs, shot_settings("local", 20000, true), 10);
  EXPECT_EQ(a.term.ambient_intensity, b.term.ambient_intensity);
  EXPECT_NE(a.term.ambient_intensity, c.term.ambient_intensity);
  for (const Vec3 p : {Vec3(0.1f, 0.0f, 0.3f), Vec3(0.3f, 0.5f, 0.2f)})
    EXPECT_EQ(a.field->at(p, {0, 1, 0}), b.field->at(p, {0, 1, 0}));
}

// Without a path count the pilot picks one for the asked error, and the result meets it (within
// a quarter: the pilot's variance is itself an estimate, and the area samples add their error).
TEST(AmbientField, PathCountFromTheTargetError) {
  const Scene s = *make_builtin_scene("cornell-box");
  EmbreeDevice device;
  const RayScene rs(device, s);
  ObscuranceSettings o;
  o.ambient = "lightshot";
  uint32_t paths[2];
  for (int i = 0; i < 2; ++i) {
    o.lightshot_error = i == 0 ? 0.005f : 0.0025f;
    std::optional<LightShotAmbient> shot;
    std::shared_ptr<const AmbientField> field;
    const AmbientTerm t = resolve_ambient(rs, o, 0, &shot, &field);
    ASSERT_TRUE(shot && field);
    paths[i] = shot->paths;
    EXPECT_GT(paths[i], kPilotPaths);
    for (int c = 0; c < 3; ++c) EXPECT_LT(field->global_error()[c] / t.ambient_intensity[c], 1.25 * o.lightshot_error);
  }
  // The same pilot scaled: four times the paths for half the error.
  EXPECT_NEAR(double(paths[1]) / paths[0], 4.0, 0.01);
}

// A light animation (4.6's time-dependent ambient term): the lamp moves 5 mm per frame. With the
// same seed every frame the paths are the same random walks from a moved light, so IA changes
// smoothly; with a seed per frame each frame's IA has its own noise and flickers. The correlated
// frame-to-frame change is far below the independent one, which is about sqrt(2) x the standard
// error.
TEST(AmbientField, MovingLightWithTheSameSeedsDoesNotFlicker) {
  const int frames = 8;
  std::vector<double> same, own, errors;
  for (int f = 0; f < frames; ++f) {
    Scene s = *make_builtin_scene("cornell-box");
    for (SceneObject& o : s.objects)
      if (o.name == "light")
        for (Vec3& p : o.mesh.positions) p.x += 0.005f * f;
    EmbreeDevice device;
    const RayScene rs(device, s);
    const Measured a = measure(rs, shot_settings("local", 50000, true), 11);
    const Measured b = measure(rs, shot_settings("local", 50000, true), 1000 + f);
    // An open stretch of floor, and the ceiling above it.
    same.push_back(a.field->at({0.1f, 0.0f, 0.45f}, {0, 1, 0}).r + a.field->at({0.1f, 0.548f, 0.45f}, {0, -1, 0}).r);
    own.push_back(b.field->at({0.1f, 0.0f, 0.45f}, {0, 1, 0}).r + b.field->at({0.1f, 0.548f, 0.45f}, {0, -1, 0}).r);
    errors.push_back(a.field->global_error().r / a.term.ambient_intensity.r);
  }
  double same2 = 0, own2 = 0;
  for (int f = 1; f < frames; ++f) {
    same2 += std::pow(same[f] / same[f - 1] - 1, 2) / (frames - 1);
    own2 += std::pow(own[f] / own[f - 1] - 1, 2) / (frames - 1);
  }
  // RMS relative change per frame, recorded as test properties (--gtest_output=json shows them).
  ::testing::Test::RecordProperty("rms_change_same_seeds", std::to_string(std::sqrt(same2)));
  ::testing::Test::RecordProperty("rms_change_own_seeds", std::to_string(std::sqrt(own2)));
  EXPECT_LT(std::sqrt(same2), 0.25 * std::sqrt(own2)) << "same seeds " << std::sqrt(same2) << ", own seeds "
                                                      << std::sqrt(own2);
  EXPECT_GT(std::sqrt(own2), errors[0]) << "independent frames differ by about sqrt(2) x their error";
}

TEST(AmbientField, OrientationWeightsOfAUnitNormalSumToOne) {
  for (const Vec3 n : {Vec3(0, 1, 0), normalize(Vec3(1, -2, 3)), normalize(Vec3(-1, -1, -1))}) {
    const std::array<float, 6> w = orientation_weights(n);
    float sum = 0;
    for (float x : w) sum += x;
    EXPECT_NEAR(sum, 1.0f, 1e-6f);
  }
  EXPECT_EQ(orientation_weights({0, -1, 0})[3], 1.0f);
}

}  // namespace
}  // namespace obscura
