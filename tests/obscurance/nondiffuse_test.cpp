// Obscurance rays meeting non-diffuse surfaces (dissertation 6.2.2-6.2.4) against closed forms:
// a diffuse floor under a mirror ceiling for each policy, a mixed diffuse/mirror ceiling, a
// translucent occluder, a fully transparent pane of index 1, alpha-cut cards, and the inner
// obscurance of a translucent slab. Each W is the mean of 32 estimates by different elements,
// independent randomisations whatever the sampler (support/replicas.h), so the tolerances come
// from their spread (Student t at 1e-5 false alarms per comparison), not from the sample-variance
// standard error, which overstates the Halton sampler's error about 100x.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "geometry/primitives.h"
#include "obscurance/estimator.h"
#include "obscurance/inner_obscurance.h"
#include "sampling/sampler.h"
#include "support/analytic_scenes.h"
#include "support/closed_forms.h"
#include "support/replicas.h"

namespace obscura {
namespace {

constexpr int kReplicas = 32;
constexpr float kHalf = 100.0f;  // planes this wide are infinite for rays limited to dmax

Material diffuse(const std::string& name, Rgb color) {
  Material m;
  m.name = name;
  m.color = color;
  return m;
}

Material mirror() {
  Material m;
  m.name = "mirror";
  m.diffuse = 0;
  m.specular = 1;
  return m;
}

// A ceiling facing down at height h and, optionally, a floor facing up at y = 0.
Scene ceiling_scene(float h, const Material& ceiling, std::optional<Rgb> floor) {
  Scene s;
  s.source = "test:ceiling";
  const uint32_t c = s.add_material(ceiling);
  s.objects.push_back({"ceiling", make_quad({-kHalf, h, -kHalf}, {2 * kHalf, 0, 0}, {0, 0, 2 * kHalf}), c});
  if (floor) {
    const uint32_t f = s.add_material(diffuse("floor", *floor));
    s.objects.push_back({"floor", make_quad({-kHalf, 0, -kHalf}, {0, 0, 2 * kHalf}, {2 * kHalf, 0, 0}), f});
  }
  return s;
}

// kReplicas estimates of W at the origin (normal +y), by elements 77, 78, ...
struct Replicated {
  ObscuranceEstimate first;  // element 77's estimate
  std::array<std::vector<double>, 3> w;
  uint64_t rays = 0, traced = 0;  // over all replicas
};

Replicated estimate_at_origin(const Scene& scene, NonDiffuseSettings nd, bool cb, Rgb rave,
                              const std::string& sampler_name = "halton", const std::string& rho = "sqrt",
                              float dmax = 1.25f, uint32_t rays = 4096) {
  EmbreeDevice device;
  const RayScene rs(device, scene);
  const auto falloff = make_falloff(rho);
  const auto sampler = make_sampler(sampler_name, rays, 11);
  const ObscuranceEstimator est(rs, *falloff, *sampler, dmax, cb, rave, nd);
  Replicated out;
  for (int k = 0; k < kReplicas; ++k) {
    const ObscuranceEstimate e = est.estimate({0, 0, 0}, {0, 1, 0}, {0, 1, 0}, 77 + k, Dim::Obscurance);
    if (k == 0) out.first = e;
    out.rays += e.rays;
    out.traced += e.traced;
    for (int ch = 0; ch < 3; ++ch) out.w[ch].push_back(e.w[ch]);
  }
  return out;
}

// The ray offsets (accel offset_scale: 1e-5 + 8e-6 |p|, under 2e-5 within dmax of the origin)
// bring every plane a ray meets up to `delta` nearer, `delta` the sum of the offsets on its
// path: the deterministic error allowed is W's change between the closed form at the planes'
// heights and at delta nearer (`w_at(shift)` gives the closed form with every height lowered by shift).
template <typename ClosedForm>
double offset_allowance(ClosedForm w_at, double delta) {
  return std::fabs(w_at(delta) - w_at(0.0)) + 1e-6;
}

// The mean of the replicas matches `exact` per channel, and the tolerance is small enough that
// a bias of 2 x `power` (relative) would fail.
void expect_w(const Replicated& e, Rgb exact, Rgb allowance, const std::string& what, double power = 0.01) {
  for (int ch = 0; ch < 3; ++ch) {
    EXPECT_TRUE(testing::mean_matches(e.w[ch], exact[ch], allowance[ch])) << what << " channel " << ch;
    EXPECT_LE(testing::mean_tolerance(e.w[ch], allowance[ch]), power * exact[ch] + 1e-6)
        << what << ": tolerance too large for the test to fail";
  }
}

struct MirrorCase {
  NonDiffusePolicy policy;
  std::string sampler;
  bool color_bleeding;
};

class MirrorCeiling : public ::testing::TestWithParam<MirrorCase> {};

// A diffuse floor (reflectivity Rf) under a mirror ceiling at height h: a ray at cos(theta) = mu
// meets the mirror at h / mu and, reflected, the floor at 2h / mu. Policy (b) sums the segments:
// W is the diffuse formula for a plane of reflectivity Rf at height 2h. Policy (a) keeps the first
// segment: the formula at height h with reflectivity Rf. Policy (c): every ray gives Rave.
TEST_P(MirrorCeiling, MatchesClosedForm) {
  const MirrorCase c = GetParam();
  const float h = 0.25f, dmax = 1.25f;
  const Rgb rf(0.8f, 0.5f, 0.2f), rave(0.3f, 0.45f, 0.6f);
  for (float floor_diffuse : {1.0f, 0.5f}) {  // 0.5: the rest absorbed, R = 0.5 Rf
    Scene scene = ceiling_scene(h, mirror(), rf);
    scene.materials[1].diffuse = floor_diffuse;
    NonDiffuseSettings nd;
    nd.policy = c.policy;
    const Replicated e = estimate_at_origin(scene, nd, c.color_bleeding, rave, c.sampler);
    Rgb exact, allowance;
    for (int ch = 0; ch < 3; ++ch) {
      const double open = c.color_bleeding ? rave[ch] : 1.0, r = c.color_bleeding ? floor_diffuse * rf[ch] : 1.0;
      auto w_at = [&](double shift) { return testing::mirror_ceiling_obscurance(c.policy, "sqrt", h - shift, dmax, r, open); };
      exact[ch] = float(w_at(0));
      allowance[ch] = float(offset_allowance(w_at, 3e-5));  // the origin's and the mirror's offsets
    }
    const std::string what = std::string(nondiffuse_policy_name(c.policy)) + " floor diffuse " + std::to_string(floor_diffuse);
    expect_w(e, exact, allowance, what, c.sampler == "random" ? 0.02 : 0.002);
    if (c.policy == NonDiffusePolicy::kAmbient) {
      EXPECT_LT(e.first.variance.max_component(), 1e-10f) << "every ray gives Rave (up to rounding)";
      EXPECT_LE(e.first.traced, e.first.rays) << "policy (c) traces no extra rays";
    } else {
      EXPECT_GT(e.first.traced, e.first.rays) << "mirror hits are followed";
    }
  }
  // The three policies must differ here, or the test could not tell them apart.
  const double b = testing::plane_obscurance("sqrt", 2 * h, dmax, 1, 1), a = testing::plane_obscurance("sqrt", h, dmax, 1, 1);
  EXPECT_GT(b - a, 0.1);
}

std::vector<MirrorCase> mirror_cases() {
  std::vector<MirrorCase> cases;
  for (NonDiffusePolicy p :
       {NonDiffusePolicy::kReflectDistance, NonDiffusePolicy::kReflectSum, NonDiffusePolicy::kAmbient})
    for (const char* s : {"random", "halton", "sobol"})
      for (bool cb : {false, true}) cases.push_back({p, s, cb});
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Policies, MirrorCeiling, ::testing::ValuesIn(mirror_cases()),
                         [](const ::testing::TestParamInfo<MirrorCase>& info) {
                           std::string name = nondiffuse_policy_name(info.param.policy);
                           for (char& ch : name)
                             if (ch == '-') ch = '_';
                           return name + "_" + info.param.sampler + (info.param.color_bleeding ? "_cb" : "");
                         });

// Mixed material (6.2.4): half diffuse (colour Rc), half mirror. One lobe per hit, chosen by its
// fraction: W = a1^2 Rave + 0.5 Rc I(a1) + 0.5 [(a2^2 - a1^2) Rave + Rf I(a2)], a1 = h/dmax,
// a2 = 2h/dmax (policy b), and no more than one extra ray per mirror choice.
TEST(MixedMaterial, OneLobePerHitMatchesTheMixture) {
  const float h = 0.25f, dmax = 1.25f;
  const Rgb rf(0.8f, 0.5f, 0.2f), rc(0.1f, 0.6f, 0.9f), rave(0.3f, 0.45f, 0.6f);
  Material m = diffuse("half", rc);
  m.diffuse = 0.5f;
  m.specular = 0.5f;
  const Scene scene = ceiling_scene(h, m, rf);
  const double a1 = h / dmax, a2 = 2 * h / dmax;
  Rgb exact, allowance;
  for (int ch = 0; ch < 3; ++ch) {
    auto w_at = [&](double shift) {
      const double b1 = (h - shift) / dmax, b2 = 2 * (h - shift) / dmax;
      return b1 * b1 * rave[ch] + 0.5 * rc[ch] * testing::plane_hit_integral("sqrt", b1) +
             0.5 * ((b2 * b2 - b1 * b1) * rave[ch] + rf[ch] * testing::plane_hit_integral("sqrt", b2));
    };
    exact[ch] = float(w_at(0));
    allowance[ch] = float(offset_allowance(w_at, 3e-5));
  }
  for (const char* sampler : {"random", "halton"}) {
    const Replicated e = estimate_at_origin(scene, {}, true, rave, sampler);
    // The lobe choice's 1-D stream is stratified on its own, not jointly with the directions: Halton
    // errs here about half as much as random, not 100x less.
    expect_w(e, exact, allowance, std::string("mixed ") + sampler, sampler == std::string("random") ? 0.02 : 0.01);
    // Rays that hit the ceiling (1 - a1^2 of them) continue with probability 1/2: about
    // rays * (1 + (1 - a1^2) / 2) traced, never twice the rays.
    const double expected_traced = double(e.rays) * (1 + (1 - a1 * a1) / 2);
    EXPECT_NEAR(double(e.traced), expected_traced, 0.01 * double(e.rays)) << sampler;
  }
}

// A translucent occluder: R(Q) = k Rave, rho = 1, for k = 0 (black) and 1 (Rave).
TEST(TranslucentOccluder, GivesAFractionOfRave) {
  const float h = 0.5f, dmax = 1.25f;
  Material m = diffuse("wax", Rgb(0.9f));
  m.diffuse = 0;
  m.translucent = 1;
  const Scene scene = ceiling_scene(h, m, std::nullopt);
  const Rgb rave(0.3f, 0.45f, 0.6f);
  const double a = h / dmax;
  for (float k : {0.0f, 0.25f, 1.0f}) {
    NonDiffuseSettings nd;
    nd.translucent_occluder = k;
    const Replicated e = estimate_at_origin(scene, nd, true, rave, "random");
    Rgb exact, allowance;
    for (int ch = 0; ch < 3; ++ch) {
      auto w_at = [&](double shift) {
        const double b = (h - shift) / dmax;
        return b * b * rave[ch] + (1 - b * b) * k * rave[ch];
      };
      exact[ch] = float(w_at(0));
      allowance[ch] = float(offset_allowance(w_at, 1e-5));
    }
    expect_w(e, exact, allowance, "k=" + std::to_string(k), 0.05);
  }
}

// A pane of index 1 (no Fresnel reflection, no bending) between the point and a diffuse wall:
// under policy (b) the segments sum to the distance to the wall, so W is the wall's W, ray for ray.
TEST(TransparentPane, IndexOneLeavesWUnchanged) {
  const float h = 0.5f, dmax = 1.25f;
  const Rgb rw(0.7f, 0.4f, 0.1f), rave(0.3f, 0.45f, 0.6f);
  Scene wall_only = ceiling_scene(h, diffuse("wall", rw), std::nullopt);
  Scene with_pane = ceiling_scene(h, diffuse("wall", rw), std::nullopt);
  const uint32_t p = testing::add_index_one_pane(with_pane, kHalf);
  for (bool cb : {false, true}) {
    const Replicated a = estimate_at_origin(wall_only, {}, cb, rave, "halton");
    const Replicated b = estimate_at_origin(with_pane, {}, cb, rave, "halton");
    for (int k = 0; k < kReplicas; ++k)
      for (int ch = 0; ch < 3; ++ch) ASSERT_NEAR(b.w[ch][k], a.w[ch][k], 2e-4) << "cb=" << cb << " channel " << ch;
    EXPECT_GT(b.first.traced, a.first.traced) << "the pane must actually be crossed";
    Rgb exact, allowance;
    for (int ch = 0; ch < 3; ++ch) {
      auto w_at = [&](double shift) {
        return testing::plane_obscurance("sqrt", h - shift, dmax, cb ? rw[ch] : 1.0, cb ? rave[ch] : 1.0);
      };
      exact[ch] = float(w_at(0));
      allowance[ch] = float(offset_allowance(w_at, 5e-5));  // the origin's and two crossings' offsets
    }
    expect_w(b, exact, allowance, "pane", 0.002);
  }
  // With ior 1.5 the pane reflects some rays back down (Fresnel): W changes, so the test can fail.
  with_pane.materials[p].ior = 1.5f;
  const Replicated a = estimate_at_origin(wall_only, {}, true, rave, "halton");
  const Replicated b = estimate_at_origin(with_pane, {}, true, rave, "halton");
  EXPECT_GT(std::fabs(b.first.w.r - a.first.w.r), 1e-3);
}

// A card whose alpha is 0 everywhere occludes nothing (W = Rave, or 1), for closest-hit and
// any-hit queries alike; with alpha 1 it is an ordinary plane.
TEST(AlphaCutCard, TransparentCardOccludesNothing) {
  const float h = 0.3f, dmax = 1.25f;
  const Rgb rave(0.3f, 0.45f, 0.6f), rc(0.5f);
  for (float alpha : {0.0f, 1.0f}) {
    Material card = diffuse("card", rc);
    card.alpha_texture = std::make_shared<const Texture>(2, 2, std::vector<Rgb>(4, Rgb(1.0f)), std::vector<float>(4, alpha));
    const Scene scene = ceiling_scene(h, card, std::nullopt);
    for (const char* rho : {"sqrt", "step"}) {
      for (bool cb : {false, true}) {
        const Replicated e = estimate_at_origin(scene, {}, cb, rave, "random", rho);
        Rgb exact, allowance;
        for (int ch = 0; ch < 3; ++ch) {
          const double open = cb ? rave[ch] : 1.0;
          auto w_at = [&](double shift) {
            return alpha == 0 ? open : testing::plane_obscurance(rho, h - shift, dmax, cb ? rc[ch] : 1.0, open);
          };
          exact[ch] = float(w_at(0));
          allowance[ch] = float(offset_allowance(w_at, 1e-5));
        }
        if (alpha == 0) {
          EXPECT_EQ(e.first.w, exact) << rho << " cb=" << cb;
        } else {
          expect_w(e, exact, allowance, std::string("opaque card ") + rho, rho == std::string("step") ? 0.1 : 0.05);
        }
      }
    }
    EmbreeDevice device;
    const RayScene rs(device, scene);
    Hit hit;
    const Ray up{{0, 0, 0}, {0, 1, 0}};
    EXPECT_EQ(rs.intersect(up, &hit), alpha != 0);
    EXPECT_EQ(rs.occluded(up), alpha != 0);
  }
}

// A blended card (glTF BLEND) of constant coverage c lets each ray through with probability 1 - c,
// whatever else the ray does: W = c W_plane + (1 - c) open. The random sampler's rays are
// independent, so the estimator's own standard error applies. Coverage 0 occludes nothing and
// coverage 1 is an ordinary plane; the same ray decides alike every time it is traced.
TEST(AlphaBlendCard, CoverageIsTheProbabilityOfStopping) {
  const float h = 0.3f, dmax = 1.25f;
  const Rgb rave(0.3f, 0.45f, 0.6f), rc(0.5f);
  for (float coverage : {0.0f, 0.25f, 0.5f, 1.0f}) {
    Material card = diffuse("card", rc);
    card.alpha_mode = Material::AlphaMode::kBlend;
    card.alpha_factor = coverage;
    if (coverage == 1.0f)  // a texture of coverage 1 (factor 1 alone is no cut-out at all)
      card.alpha_texture = std::make_shared<const Texture>(2, 2, std::vector<Rgb>(4, Rgb(1.0f)), std::vector<float>(4, 1.0f));
    const Scene scene = ceiling_scene(h, card, std::nullopt);
    ASSERT_TRUE(scene.materials[0].is_alpha_cut());
    for (const char* rho : {"sqrt", "step"}) {
      for (bool cb : {false, true}) {
        const Replicated e = estimate_at_origin(scene, {}, cb, rave, "random", rho);
        Rgb exact, allowance;
        for (int ch = 0; ch < 3; ++ch) {
          const double open = cb ? rave[ch] : 1.0;
          auto w_at = [&](double shift) {
            return coverage * testing::plane_obscurance(rho, h - shift, dmax, cb ? rc[ch] : 1.0, open) +
                   (1 - coverage) * open;
          };
          exact[ch] = float(w_at(0));
          allowance[ch] = float(offset_allowance(w_at, 1e-5));
        }
        if (coverage == 0) {
          EXPECT_EQ(e.first.w, exact) << rho << " cb=" << cb;
        } else {
          expect_w(e, exact, allowance, "blended card, coverage " + std::to_string(coverage) + " " + rho,
                   rho == std::string("step") ? 0.1 : 0.05);
        }
        EXPECT_EQ(estimate_at_origin(scene, {}, cb, rave, "random", rho).w, e.w) << "not deterministic";
      }
    }
    // Straight up from n points spread over the floor: the stopped fraction is binomial(n, c),
    // and closest-hit and any-hit queries of one ray agree.
    EmbreeDevice device;
    const RayScene rs(device, scene);
    const int n = 20000;
    int stopped = 0;
    for (int i = 0; i < n; ++i) {
      const Ray up{{0.001f * (i % 200), 0, 0.001f * (i / 200)}, {0, 1, 0}};
      Hit hit;
      const bool hits = rs.intersect(up, &hit);
      EXPECT_EQ(rs.occluded(up), hits);
      stopped += hits;
    }
    EXPECT_NEAR(double(stopped) / n, coverage, 4.5 * std::sqrt(coverage * (1 - coverage) / n) + 1e-9);
  }
}

// Inner obscurance (eq. 6.1) at a point on one face of an infinite slab of thickness t, looking in:
// a cosine ray at mu meets the other face at t / mu, so with b = t / dmax_m and u = mu^2,
// G = integral_{b^2}^1 (1 - sqrt(b / sqrt(u))) du = 1 + b^2 / 3 - (4/3) sqrt(b); 0 once t >= dmax_m.
TEST(InnerObscurance, SlabMatchesClosedForm) {
  const float inner_dmax = 1.0f;
  for (float t : {0.1f, 0.3f, 0.6f, 1.5f}) {
    Scene s;
    s.source = "test:slab";
    Material wax = diffuse("wax", Rgb(0.9f));
    wax.diffuse = 0;
    wax.translucent = 1;
    wax.inner_dmax = inner_dmax;
    const uint32_t m = s.add_material(wax);
    s.objects.push_back({"slab", make_box({-kHalf, 0, -kHalf}, {kHalf, t, kHalf}), m});
    EmbreeDevice device;
    const RayScene rs(device, s);
    for (const char* name : {"random", "halton"}) {
      const auto sampler = make_sampler(name, 4096, 5);
      // On the bottom face, whose inside is +y; kReplicas elements.
      std::vector<double> g;
      for (int k = 0; k < kReplicas; ++k)
        g.push_back(estimate_inner_obscurance(rs, *sampler, {0, 0, 0}, {0, 1, 0}, {0, 1, 0}, inner_dmax, 9 + k,
                                              Dim::Obscurance)
                        .g);
      const double b = t / inner_dmax;
      const double exact = b >= 1 ? 0.0 : 1 + b * b / 3 - 4.0 / 3.0 * std::sqrt(b);
      // The origin's offset of 1e-5 into the slab thins it by that much: G at t - 1e-5.
      const double bt = (t - 1e-5) / inner_dmax;
      const double thinner = bt >= 1 ? 0.0 : 1 + bt * bt / 3 - 4.0 / 3.0 * std::sqrt(bt);
      const double allowance = std::fabs(thinner - exact) + 1e-6;
      EXPECT_TRUE(testing::mean_matches(g, exact, allowance)) << "t=" << t << " " << name;
      if (exact > 0)
        EXPECT_LT(testing::mean_tolerance(g, allowance), (name == std::string("random") ? 0.05 : 0.01) * exact)
            << "t=" << t << " " << name << ": tolerance too large for the test to fail";
    }
  }
  // Thin parts glow more than thick ones.
  EXPECT_GT(1 + 0.01 / 3 - 4.0 / 3.0 * std::sqrt(0.1), 1 + 0.09 / 3 - 4.0 / 3.0 * std::sqrt(0.3));
}

}  // namespace
}  // namespace obscura
