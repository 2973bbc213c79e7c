// estimate_many (the rays of many points traced as Embree streams) against estimate (one point,
// single rays): the same estimates for every sampler, falloff, colour bleeding, non-diffuse
// material (mirrors, glass, mixed), and ray counts below, at and above what one stream holds.
// Scenes above RayScene::kPacketStreamTriangles trace the stream ray by ray: bit for bit equal.
// Tiny ones use Embree's packet streams, whose triangle tests may place a hit a float ULP or two
// from the single-ray one, so W may differ by a few ULPs (kUlps below). Step rho's any-hit
// queries go to Embree's ray packets on every scene, whose answers are those of single rays (a
// ray answered otherwise would move W by a whole ray's share, 1 / rays). Any logic difference
// (another sample, a lost ray, a wrong weight) moves W by orders of magnitude more. Ray counts
// must match exactly, and a second call must reproduce the first bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <ostream>
#include <string>
#include <vector>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "accel/ray_stream.h"
#include "geometry/primitives.h"
#include "obscurance/estimator.h"
#include "sampling/hash.h"
#include "sampling/sampler.h"
#include "sampling/warp.h"
#include "scene/scene_loader.h"

namespace obscura {
namespace {

bool same_bits(const Rgb& a, const Rgb& b) { return std::memcmp(&a, &b, sizeof(Rgb)) == 0; }

// W lies in [0, 1]: 4 ULPs of 1.
constexpr float kUlps = 4 * 0x1p-24f;
bool close(const Rgb& a, const Rgb& b, float tolerance) {
  for (int c = 0; c < 3; ++c)
    if (!(std::fabs(a[c] - b[c]) <= tolerance)) return false;
  return true;
}

// Surface points of `rs`, found by rays from the middle of its bounds in well-spread directions,
// with their normals turned towards the ray (the side the obscurance hemisphere faces).
std::vector<ObscuranceQuery> surface_points(const RayScene& rs, size_t count) {
  std::vector<ObscuranceQuery> points;
  const Vec3 centre = rs.bounds().center();
  for (size_t i = 0; points.size() < count && i < 4 * count; ++i) {
    const Vec2 u{hash_to_float(hash_combine(i, 1)), hash_to_float(hash_combine(i, 2))};
    const Ray ray{centre, uniform_sphere(u)};
    Hit hit;
    if (!rs.intersect(ray, &hit)) continue;
    const SurfacePoint sp = rs.surface(ray, hit);
    points.push_back({sp.position, sp.geometric_normal, sp.shading_normal, 1000 + i});
  }
  return points;
}

struct Case {
  std::string scene, sampler, rho;
  bool color_bleeding;
  uint32_t rays;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.scene << " " << c.sampler << " " << c.rho << (c.color_bleeding ? " colour bleeding " : " ") << c.rays << " rays";
}

class EstimateMany : public ::testing::TestWithParam<Case> {};

TEST_P(EstimateMany, EqualsEstimate) {
  const Case c = GetParam();
  const Scene scene = load_scene(c.scene);
  EmbreeDevice device(1);
  const RayScene rs(device, scene);
  const auto falloff = make_falloff(c.rho);
  const auto sampler = make_sampler(c.sampler, c.rays, 3);
  const float dmax = 0.4f * length(rs.bounds().diagonal());
  const ObscuranceEstimator est(rs, *falloff, *sampler, dmax, c.color_bleeding, Rgb(0.4f, 0.5f, 0.6f));
  const std::vector<ObscuranceQuery> points = surface_points(rs, c.rays > 1000 ? 8 : 300);
  ASSERT_GT(points.size(), 4u);
  const float tolerance = scene.triangle_count() <= RayScene::kPacketStreamTriangles ? kUlps : 0.0f;
  std::vector<ObscuranceEstimate> many(points.size());
  ObscuranceScratch scratch;
  est.estimate_many(points.data(), points.size(), Dim::Obscurance, many.data(), scratch);
  size_t differing = 0;
  double w_sum = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    const ObscuranceQuery& q = points[i];
    const ObscuranceEstimate one = est.estimate(q.p, q.ng, q.ns, q.element, Dim::Obscurance);
    // The variance is of one ray's value: up to 1, its error like W's times the ray count.
    const bool same = close(one.w, many[i].w, tolerance) && close(one.variance, many[i].variance, tolerance * c.rays) &&
                      one.rays == many[i].rays && one.traced == many[i].traced;
    if (!same && ++differing <= 3)
      ADD_FAILURE() << "point " << i << ": estimate " << one.w.r << " " << one.w.g << " " << one.w.b << " ("
                    << one.traced << " rays), estimate_many " << many[i].w.r << " " << many[i].w.g << " "
                    << many[i].w.b << " (" << many[i].traced << " rays)";
    w_sum += one.w.r;
  }
  EXPECT_EQ(differing, 0u);
  // The comparison must be able to fail: the points see something, and not everything.
  EXPECT_GT(w_sum, 0.0);
  EXPECT_LT(w_sum, double(points.size()));
  // A warm scratch gives the same again (nothing carried over between calls).
  std::vector<ObscuranceEstimate> again(points.size());
  est.estimate_many(points.data(), points.size(), Dim::Obscurance, again.data(), scratch);
  for (size_t i = 0; i < points.size(); ++i) EXPECT_TRUE(same_bits(again[i].w, many[i].w)) << "point " << i;
}

std::vector<Case> cases() {
  std::vector<Case> out;
  for (const std::string& s : sampler_names()) out.push_back({"builtin:cornell-box", s, "sqrt", true, 5});
  for (const char* rho : {"sqrt", "step", "exp", "linear"})
    for (bool cb : {false, true}) out.push_back({"builtin:cornell-box", "halton", rho, cb, 16});
  // 300 rays: three points per stream; 2000: one point over the stream's capacity.
  out.push_back({"builtin:cornell-box", "sobol", "sqrt", true, 300});
  out.push_back({"builtin:cornell-box", "random", "step", false, 2000});
  // Step rho on a diffuse scene above kPacketStreamTriangles: its rays go to Embree's ray
  // packets (OcclusionStream), which must answer as single rays do, bit for bit.
  out.push_back({"builtin:kitchen-vase", "halton", "step", false, 16});
  out.push_back({"builtin:kitchen-vase", "sobol", "step", true, 5});
  // Mirrors, glass, wax and mixed lobes: rays followed past non-diffuse hits.
  for (const char* scene : {"builtin:kitchen-vase-mirror", "builtin:kitchen-vase-glass", "builtin:kitchen-vase-mixed"})
    for (const char* rho : {"sqrt", "step"}) out.push_back({scene, "halton", rho, true, 8});
  return out;
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  std::string scene = info.param.scene.substr(info.param.scene.find(':') + 1);
  for (char& ch : scene)
    if (ch == '-') ch = '_';
  return scene + "_" + info.param.sampler + "_" + info.param.rho + (info.param.color_bleeding ? "_cb_" : "_nocb_") +
         std::to_string(info.param.rays);
}

INSTANTIATE_TEST_SUITE_P(Cases, EstimateMany, ::testing::ValuesIn(cases()), case_name);

TEST(RayStream, AnswersAsSingleRays) {
  const Scene scene = load_scene("builtin:cornell-box");
  EmbreeDevice device(1);
  const RayScene rs(device, scene);
  const Vec3 centre = rs.bounds().center();
  RayStream closest, any;
  std::vector<Ray> rays;
  for (uint64_t i = 0; i < 500; ++i) {
    const Vec2 u{hash_to_float(hash_combine(i, 5)), hash_to_float(hash_combine(i, 6))};
    // Lengths from 0 to past the walls, so both answers occur.
    rays.push_back(Ray{centre, uniform_sphere(u), 0.5f * hash_to_float(hash_combine(i, 7))});
    closest.push(rays.back());
    any.push(rays.back());
  }
  rs.intersect(closest);
  rs.occluded(any);
  size_t hits = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    Hit one, stream;
    const bool found = rs.intersect(rays[i], &one);
    ASSERT_EQ(closest.hit(i, &stream), found) << "ray " << i;
    ASSERT_EQ(any.occluded(i), rs.occluded(rays[i])) << "ray " << i;
    if (!found) continue;
    ++hits;
    EXPECT_EQ(stream.object, one.object);
    EXPECT_EQ(stream.triangle, one.triangle);
    EXPECT_NEAR(stream.t, one.t, 1e-5f * one.t);
  }
  EXPECT_GT(hits, 50u);
  EXPECT_LT(hits, rays.size() - 50);
}

// OcclusionStream (Embree's 16-wide ray packets, rays grouped by octant as pushed) answers every
// ray as RayScene::occluded(ray) does, once per ray with the ray's own tag, on devices with native
// 16-wide packets and, through Embree's packet streams, on those without (an AVX2 device).
TEST(OcclusionStream, AnswersAsSingleRays) {
  const Scene scene = load_scene("builtin:kitchen-vase");
  for (const char* isa : {"", "avx2"}) {
    EmbreeDevice device(1, isa);
    const RayScene rs(device, scene);
    const Vec3 centre = rs.bounds().center();
    const float reach = 0.6f * length(rs.bounds().diagonal());
    OcclusionStream stream;
    std::vector<Ray> rays;
    for (int pass = 0; pass < 2; ++pass) {  // the second pass reuses the warm stream
      stream.clear();
      rays.clear();
      for (uint64_t i = 0; i < 3000 + 17 * pass; ++i) {
        const Vec2 u{hash_to_float(hash_combine(i, 5 + pass)), hash_to_float(hash_combine(i, 6))};
        // Lengths from 0 to past the walls, so both answers occur.
        rays.push_back(Ray{centre, uniform_sphere(u), reach * hash_to_float(hash_combine(i, 7))});
        stream.push(rays.back(), static_cast<uint32_t>(1000 + i));
      }
      ASSERT_EQ(stream.size(), rays.size());
      rs.occluded(stream);
      std::vector<int> seen(rays.size(), 0);
      size_t blocked = 0, differing = 0;
      stream.for_each([&](uint32_t tag, bool occluded) {
        ASSERT_GE(tag, 1000u);
        const size_t i = tag - 1000;
        ASSERT_LT(i, rays.size());
        ++seen[i];
        differing += occluded != rs.occluded(rays[i]);
        blocked += occluded;
      });
      EXPECT_EQ(differing, 0u) << "isa '" << isa << "'";
      for (size_t i = 0; i < rays.size(); ++i) ASSERT_EQ(seen[i], 1) << "ray " << i << ", isa '" << isa << "'";
      EXPECT_GT(blocked, rays.size() / 10);
      EXPECT_LT(blocked, rays.size() - rays.size() / 10);
    }
  }
}

// Blended (stochastic) coverage decides per ray in the filter function, which sees the rays of a
// packet: a packet's rays must decide as the same rays traced one by one.
TEST(OcclusionStream, BlendedCoverageDecidesAsSingleRays) {
  Scene scene;
  scene.source = "test:blended-card";
  Material card;
  card.name = "card";
  card.alpha_mode = Material::AlphaMode::kBlend;
  card.alpha_factor = 0.5f;
  scene.objects.push_back({"card", make_quad({-1, 0.3f, -1}, {2, 0, 0}, {0, 0, 2}), scene.add_material(card)});
  ASSERT_TRUE(scene.materials[0].is_alpha_cut());
  EmbreeDevice device(1);
  const RayScene rs(device, scene);
  OcclusionStream stream;
  std::vector<Ray> rays;
  for (uint32_t i = 0; i < 4000; ++i) {
    const Vec2 u{hash_to_float(hash_combine(i, 8)), hash_to_float(hash_combine(i, 9))};
    const Vec3 d = uniform_sphere(u);
    rays.push_back(Ray{{0.001f * (i % 50), 0, 0.001f * (i / 50)}, {d.x, std::fabs(d.y) + 0.5f, d.z}, 2.0f});
    rays.back().direction = normalize(rays.back().direction);
    stream.push(rays.back(), i);
  }
  rs.occluded(stream);
  size_t stopped = 0, differing = 0;
  stream.for_each([&](uint32_t i, bool occluded) {
    differing += occluded != rs.occluded(rays[i]);
    stopped += occluded;
  });
  EXPECT_EQ(differing, 0u);
  // The stopped share is binomial(n, 0.5): the filter ran for the packets.
  EXPECT_NEAR(double(stopped) / rays.size(), 0.5, 4.5 * std::sqrt(0.25 / rays.size()));
}

}  // namespace
}  // namespace obscura
