// Bakes of a diffuse floor under a mirror ceiling against the closed forms of issue 4
// (support/closed_forms.h, mirror_ceiling_obscurance), crossed over every bake target (vertex,
// patch, atlas), every non-diffuse policy, colour bleeding on and off, with --ao, and adaptive:
// mirror hits must be followed by every target as ObscuranceEstimator::estimate follows them.
// Likewise under a translucent ceiling and behind a pane of glass of index 1.
// Every baked element of the floor has the same expected W, and each is an independently
// randomised estimate, so the elements are replicas: tolerances come from their spread
// (support/replicas.h), which is the real error of the default Sobol' sampler.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "bake/bake_elements.h"
#include "bake/bake_job.h"
#include "bake/baker.h"
#include "geometry/primitives.h"
#include "scene/scene_loader.h"
#include "support/analytic_scenes.h"
#include "support/bake_run.h"
#include "support/closed_forms.h"
#include "support/replicas.h"

namespace obscura {
namespace {

constexpr float kHalf = 100.0f;  // planes this wide are infinite for rays limited to dmax
constexpr float kH = 0.25f, kDmax = 1.25f;
const Rgb kFloorR(0.8f, 0.5f, 0.2f), kRave(0.3f, 0.45f, 0.6f);

// The flat ring between the boundary of `grid` (an n x n floor_grid) and the square of half-size
// kHalf, facing up, made of the grid's own boundary vertices so that no crack (T-junction) lets
// a ray through the seam: for each side, quads between its n boundary vertices and n points
// spread along the outer side.
TriangleMesh surround(const TriangleMesh& grid, int n) {
  TriangleMesh m;
  const int sides[4][2] = {{0, 1}, {n - 1, n}, {n * n - 1, -1}, {n * (n - 1), -n}};  // start, step: a loop
  for (const auto& side : sides) {
    const uint32_t base = static_cast<uint32_t>(m.positions.size());
    for (int k = 0; k < n; ++k) {
      const Vec3 inner = grid.positions[size_t(side[0] + k * side[1])];
      m.positions.push_back(inner);
      // The outer point: the inner one scaled out to the square's border.
      m.positions.push_back(inner * (kHalf / std::max(std::fabs(inner.x), std::fabs(inner.z))));
    }
    for (uint32_t k = 0; k + 1 < uint32_t(n); ++k) {
      const uint32_t a = base + 2 * k, b = a + 1, c = a + 2, d = a + 3;  // inner k, outer k, inner k+1, outer k+1
      for (std::array<uint32_t, 3> t : {std::array<uint32_t, 3>{a, b, c}, std::array<uint32_t, 3>{c, b, d}}) {
        const Vec3 normal = cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]);
        if (normal.y < 0) std::swap(t[1], t[2]);  // face up
        m.indices.insert(m.indices.end(), t.begin(), t.end());
      }
    }
  }
  return m;
}

// The mirror ceiling facing down at kH; the baked floor, [-s, s]^2 at y = 0 facing up; and the
// ring of the same diffuse material that continues it to +-kHalf, where the reflected rays land.
Scene mirror_ceiling_over_floor(float s) {
  Scene scene;
  scene.source = "test:mirror-ceiling";
  Material mirror;
  mirror.name = "mirror";
  mirror.diffuse = 0;
  mirror.specular = 1;
  const uint32_t m = scene.add_material(mirror);
  scene.objects.push_back({"ceiling", make_quad({-kHalf, kH, -kHalf}, {2 * kHalf, 0, 0}, {0, 0, 2 * kHalf}), m});
  Material floor;
  floor.name = "floor";
  floor.color = kFloorR;
  const uint32_t f = scene.add_material(floor);
  const int n = 17;
  const TriangleMesh grid = testing::floor_grid(n, s);
  scene.objects.push_back({"floor", grid, f});
  scene.objects.push_back({"surround", surround(grid, n), f});
  return scene;
}

struct Case {
  BakeTarget target;
  NonDiffusePolicy policy;
  bool color_bleeding;
  bool adaptive;
};

std::string case_name(const Case& c) {
  std::string name = std::string(bake_target_name(c.target)) + "_" + nondiffuse_policy_name(c.policy);
  for (char& ch : name)
    if (ch == '-') ch = '_';
  return name + (c.color_bleeding ? "_cb" : "") + (c.adaptive ? "_adaptive" : "");
}

using testing::Baked;

Baked bake(const Scene& scene, const Case& c, bool ao) {
  BakeSettings settings;
  settings.target = c.target;
  settings.objects = {"floor"};
  settings.ao = ao;
  settings.rays = c.target == BakeTarget::Atlas ? 1024 : 2048;
  settings.patch_size = 0.2f;
  settings.atlas.resolution = 24;
  if (c.adaptive) {
    settings.rays = 64;
    settings.target_error = 0.004f;
    settings.max_rays = 4096;
  }
  ObscuranceSettings obscurance;
  obscurance.dmax = kDmax;
  obscurance.average_reflectivity = kRave;
  obscurance.color_bleeding = c.color_bleeding;
  obscurance.nondiffuse = nondiffuse_policy_name(c.policy);
  RenderSettings render;
  render.sampler = "sobol";  // the bake's default
  render.seed = 3;
  return testing::bake(scene, settings, obscurance, render);
}

// Baked values (one channel of W, or the ao) against the closed form exact_at(0), where
// exact_at(shift) is the closed form with every plane `shift` nearer: the ray offsets (accel
// offset_scale, 1e-5 + 8e-6 |p|) bring the planes up to `delta` (their sum along a path) nearer,
// which with float rounding is the deterministic error allowed. A bias of 2 x `detectable`
// (relative) must fail.
template <typename ClosedForm>
void expect_closed_form(const std::vector<double>& values, ClosedForm exact_at, double delta, double detectable,
                        const std::string& what) {
  const double exact = exact_at(0.0), allowance = std::fabs(exact_at(delta) - exact) + 1e-6;
  EXPECT_TRUE(testing::mean_matches(values, exact, allowance)) << what;
  EXPECT_TRUE(testing::each_matches(values, exact, allowance)) << what;
  EXPECT_LT(testing::mean_tolerance(values, allowance), detectable * exact) << what << ": a small bias must fail";
}

std::vector<double> channel(const BakeValues& values, int ch) {
  std::vector<double> out;
  for (size_t i = 0; i < values.size(); ++i) out.push_back(ch < 3 ? values.obscurance[i][ch] : values.ao[i]);
  return out;
}

class MirrorCeilingBake : public ::testing::TestWithParam<Case> {};

TEST_P(MirrorCeilingBake, MatchesClosedForm) {
  const Case c = GetParam();
  const Scene scene = mirror_ceiling_over_floor(0.4f);
  const Baked b = bake(scene, c, true);
  const size_t n = b.values.size();
  ASSERT_GT(n, 40u);
  for (size_t i = 0; i < n; ++i) ASSERT_EQ(b.values.valid[i], 1) << "element " << i;
  // A bias of 1 % must fail; adaptive bakes: 2 %, since their batches of 64 points are scrambled
  // apart and stop at about the target error of independent rays.
  const double detectable = c.adaptive ? 0.01 : 0.005;
  // Offsets on a path: the floor's point and the mirror's, under 2e-5 each where these rays go.
  const double delta = 4e-5;
  for (int ch = 0; ch < 3; ++ch) {
    const double open = c.color_bleeding ? kRave[ch] : 1.0, r = c.color_bleeding ? kFloorR[ch] : 1.0;
    auto w_at = [&](double shift) { return testing::mirror_ceiling_obscurance(c.policy, "sqrt", kH - shift / 2, kDmax, r, open); };
    expect_closed_form(channel(b.values, ch), w_at, delta, detectable, "channel " + std::to_string(ch));
  }
  auto ao_at = [&](double shift) { return testing::mirror_ceiling_obscurance(c.policy, "step", kH - shift / 2, kDmax, 1, 1); };
  expect_closed_form(channel(b.values, 3), ao_at, delta, detectable, "ao");
  if (c.policy != NonDiffusePolicy::kAmbient && !c.adaptive) {
    // Every ray that meets the mirror within dmax (1 - (h / dmax)^2 of them) is followed, for W
    // and for the ao: about 1.96 rays per direction (plus the atlas's inside-geometry probes).
    uint64_t rays = 0;
    for (size_t i = 0; i < n; ++i) rays += b.values.rays[i];
    const double directions = 2.0 * n * (c.target == BakeTarget::Atlas ? 1024 : 2048);
    EXPECT_GT(double(rays), 1.5 * directions) << "mirror hits are followed";
  }
  // W does not depend on whether the ao was asked for.
  const Baked without_ao = bake(scene, c, false);
  for (size_t i = 0; i < n; ++i) ASSERT_EQ(without_ao.values.obscurance[i], b.values.obscurance[i]) << "element " << i;
}

std::vector<Case> cases() {
  std::vector<Case> out;
  for (BakeTarget t : {BakeTarget::Vertex, BakeTarget::Patch, BakeTarget::Atlas})
    for (NonDiffusePolicy p :
         {NonDiffusePolicy::kReflectDistance, NonDiffusePolicy::kReflectSum, NonDiffusePolicy::kAmbient})
      for (bool cb : {false, true}) {
        out.push_back({t, p, cb, false});
        if (t != BakeTarget::Patch) out.push_back({t, p, cb, true});  // patches are never adaptive
      }
  return out;
}

INSTANTIATE_TEST_SUITE_P(TargetsAndPolicies, MirrorCeilingBake, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& info) { return case_name(info.param); });

// A ceiling at height 0.5 that the floor's rays do not reflect from: translucent (a fraction k of
// Rave at rho = 1, for every policy), or a pane of glass of index 1 (both faces, at 0.2 and 0.21)
// under a diffuse wall, which refracts nothing and reflects nothing: under reflect-sum W is the
// wall's, under ambient every ray that meets the pane gives the open value.
enum class Occluder { kTranslucent, kPane };

struct OccluderCase {
  BakeTarget target;
  Occluder occluder;
  NonDiffusePolicy policy;
  bool color_bleeding;
};

constexpr float kWall = 0.5f;
const Rgb kWallR(0.7f, 0.4f, 0.1f);

Scene occluder_over_floor(Occluder occluder) {
  Scene scene = mirror_ceiling_over_floor(0.4f);
  scene.objects.erase(scene.objects.begin());  // no mirror
  Material top;
  top.name = "top";
  if (occluder == Occluder::kTranslucent) {
    top.diffuse = 0;
    top.translucent = 1;
  } else {
    top.color = kWallR;
  }
  const uint32_t t = scene.add_material(top);
  scene.objects.push_back({"top", make_quad({-kHalf, kWall, -kHalf}, {2 * kHalf, 0, 0}, {0, 0, 2 * kHalf}), t});
  if (occluder == Occluder::kPane) testing::add_index_one_pane(scene, kHalf);
  return scene;
}

class OccluderBake : public ::testing::TestWithParam<OccluderCase> {};

TEST_P(OccluderBake, MatchesClosedForm) {
  const OccluderCase c = GetParam();
  const Baked b = bake(occluder_over_floor(c.occluder), {c.target, c.policy, c.color_bleeding, false}, true);
  const double k = ObscuranceSettings{}.translucent_occluder;
  // Offsets on a path: the floor's point, and for the pane its two faces (under 2.5e-5 each).
  const double delta = c.occluder == Occluder::kPane ? 7e-5 : 2e-5;
  for (int ch = 0; ch < 4; ++ch) {  // W's three channels, then the ao (step rho, no colour)
    const bool ao = ch == 3;
    const double open = c.color_bleeding && !ao ? kRave[ch] : 1.0, r = c.color_bleeding && !ao ? kWallR[ch] : 1.0;
    auto exact_at = [&](double shift) {
      const double a = (kWall - shift) / kDmax;
      if (c.occluder == Occluder::kTranslucent) return a * a * open + (1 - a * a) * k * open;
      if (c.policy == NonDiffusePolicy::kAmbient) return open;
      return testing::plane_obscurance(ao ? "step" : "sqrt", kWall - shift, kDmax, r, open);
    };
    expect_closed_form(channel(b.values, ch), exact_at, delta, 0.005, ao ? "ao" : "channel " + std::to_string(ch));
  }
}

std::vector<OccluderCase> occluder_cases() {
  std::vector<OccluderCase> out;
  for (BakeTarget t : {BakeTarget::Vertex, BakeTarget::Patch, BakeTarget::Atlas})
    for (bool cb : {false, true}) {
      out.push_back({t, Occluder::kTranslucent, NonDiffusePolicy::kReflectSum, cb});
      out.push_back({t, Occluder::kPane, NonDiffusePolicy::kReflectSum, cb});
      out.push_back({t, Occluder::kPane, NonDiffusePolicy::kAmbient, cb});
    }
  return out;
}

INSTANTIATE_TEST_SUITE_P(TargetsAndOccluders, OccluderBake, ::testing::ValuesIn(occluder_cases()),
                         [](const ::testing::TestParamInfo<OccluderCase>& info) {
                           const OccluderCase& c = info.param;
                           std::string name = std::string(bake_target_name(c.target)) +
                                              (c.occluder == Occluder::kPane ? "_pane_" : "_translucent_") +
                                              nondiffuse_policy_name(c.policy);
                           for (char& ch : name)
                             if (ch == '-') ch = '_';
                           return name + (c.color_bleeding ? "_cb" : "");
                         });

// Followed rays take their lobe choices from (element, sample), never from the thread: a patch
// bake of the mixed demo (a vase with diffuse, mirror, glass and translucent lobes) is the same on
// one and two threads, W and ao.
TEST(NonDiffuseBake, PatchBakeWithMirrorsAndGlassIsTheSameOnOneAndTwoThreads) {
  const Scene scene = load_scene("builtin:kitchen-vase-mixed");
  BakeSettings settings;
  settings.target = BakeTarget::Patch;
  settings.rays = 16;
  settings.patch_size = 0.1f;
  settings.ao = true;
  BakeValues values[2];
  for (uint32_t threads : {1u, 2u}) {
    EmbreeDevice device;
    const RayScene rs(device, scene);
    Warnings warnings;
    const BakeElements elements = make_bake_elements(scene, settings, warnings);
    RenderSettings render;
    render.threads = threads;
    const Baker baker(rs, elements, settings, ObscuranceSettings{}, render);
    BakeJobOptions job;
    job.threads = threads;
    job.chunk_size = 7;  // many chunks, so the two threads interleave
    run_bake(baker, values[threads - 1], job, nullptr);
  }
  ASSERT_GT(values[0].size(), 1000u);
  for (size_t i = 0; i < values[0].size(); ++i) {
    ASSERT_EQ(values[0].obscurance[i], values[1].obscurance[i]) << "element " << i;
    ASSERT_EQ(values[0].ao[i], values[1].ao[i]) << "element " << i;
    ASSERT_EQ(values[0].rays[i], values[1].rays[i]) << "element " << i;
  }
}

}  // namespace
}  // namespace obscura
