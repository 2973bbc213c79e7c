// Atlas bakes: texels of a floor under a parallel plane against the closed form; a box and a
// sphere with generated charts have every texel valid, and lightmap lookups on both sides of
// every chart seam across smooth surface agree as well as neighbouring texels inside a chart do.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "bake/bake_elements.h"
#include "bake/bake_export.h"
#include "bake/bake_job.h"
#include "bake/bake_preview.h"
#include "bake/baker.h"
#include "geometry/primitives.h"
#include "scene/builtin_scenes.h"
#include "support/analytic_scenes.h"
#include "support/bake_run.h"
#include "support/closed_forms.h"
#include "support/replicas.h"

namespace obscura {
namespace {

using testing::bake;
using testing::Baked;

TEST(AtlasBake, FloorTexelsUnderPlaneMatchClosedForm) {
  const float h = 0.5f, dmax = 1.25f;
  const Rgb plane_r(0.8f, 0.4f, 0.2f), rave(0.3f, 0.5f, 0.7f);
  Scene scene = testing::plane_above(h, plane_r);
  Material floor;
  scene.objects.push_back({"floor", make_quad({-0.5f, 0, 0.5f}, {1, 0, 0}, {0, 0, -1}), scene.add_material(floor)});
  BakeSettings settings;
  settings.target = BakeTarget::Atlas;
  settings.atlas.resolution = 48;
  settings.rays = 1024;
  settings.objects = {"floor"};
  ObscuranceSettings obscurance;
  obscurance.dmax = dmax;
  obscurance.average_reflectivity = rave;
  const Baked b = bake(scene, settings, obscurance);
  ASSERT_GT(b.values.size(), 1000u);
  // Every texel has the same expected W and its own randomisation of the (default Halton)
  // sampler, so the texels are replicas: their spread is the real error (support/replicas.h),
  // about 100x below the sample-variance standard error.
  for (size_t i = 0; i < b.values.size(); ++i) ASSERT_EQ(b.values.valid[i], 1) << "texel " << i;
  for (int ch = 0; ch < 3; ++ch) {
    const double exact = testing::plane_obscurance("sqrt", h, dmax, plane_r[ch], rave[ch]);
    // The ray origins sit up to 1.6e-5 above the floor (accel offset_scale): the plane that much nearer.
    const double allowance =
        std::fabs(testing::plane_obscurance("sqrt", h - 1.6e-5, dmax, plane_r[ch], rave[ch]) - exact) + 1e-6;
    std::vector<double> w;
    for (const Rgb& v : b.values.obscurance) w.push_back(v[ch]);
    EXPECT_TRUE(testing::mean_matches(w, exact, allowance)) << "channel " << ch;
    EXPECT_TRUE(testing::each_matches(w, exact, allowance)) << "channel " << ch;
    EXPECT_LT(testing::mean_tolerance(w, allowance), 0.002 * exact) << "a 0.4 % bias must fail";
  }
}

// Positions quantised for welding: the meshes repeat corner positions exactly.
using Key = std::tuple<float, float, float>;
Key key(Vec3 p) { return {p.x, p.y, p.z}; }
float length2d(Vec2 v) { return std::sqrt(v.x * v.x + v.y * v.y); }

TEST(AtlasBake, BoxAndSphereTexelsValidAndSeamsNoRougherThanCharts) {
  Scene scene;
  scene.source = "test:box-and-sphere";
  Material white;
  const uint32_t mat = scene.add_material(white);
  scene.objects.push_back({"floor", make_quad({-2, 0, 2}, {4, 0, 0}, {0, 0, -4}), mat});
  // Both float above the floor: no texel starts inside anything.
  scene.objects.push_back({"box", make_box({-0.8f, 0.1f, -0.3f}, {-0.2f, 0.7f, 0.3f}), mat});
  scene.objects.push_back({"sphere", make_sphere({0.5f, 0.45f, 0}, 0.35f, 24, 12, false), mat});
  BakeSettings settings;
  settings.target = BakeTarget::Atlas;
  settings.atlas.resolution = 192;
  settings.atlas.padding = 2;
  settings.rays = 256;
  settings.objects = {"box", "sphere"};
  ObscuranceSettings obscurance;
  obscurance.dmax = 0.5f;
  const Baked b = bake(scene, settings, obscurance);
  ASSERT_GT(b.values.size(), 3000u);
  for (size_t i = 0; i < b.values.size(); ++i) ASSERT_EQ(b.values.valid[i], 1) << "texel " << i;
  const Image lightmap = lightmap_image(b.elements, b.values, settings.atlas.padding);
  const float texel = 1.0f / settings.atlas.resolution;

  // Seams: edges shared by two triangles (welded by position) whose lightmap corners differ.
  double seam2 = 0, inside2 = 0, worst = 0;
  size_t seams = 0, samples = 0;
  for (uint32_t obj : {1u, 2u}) {
    const TriangleMesh& mesh = scene.objects[obj].mesh;
    const std::vector<Vec2>& uv = b.elements.atlas.corner_uvs[obj];
    std::map<std::pair<Key, Key>, std::vector<std::pair<size_t, size_t>>> edges;  // -> (corner a, corner b)
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
      for (size_t k = 0; k < 3; ++k) {
        const size_t a = 3 * t + k, c = 3 * t + (k + 1) % 3;
        Key ka = key(mesh.positions[mesh.indices[a]]), kc = key(mesh.positions[mesh.indices[c]]);
        if (kc < ka) std::swap(ka, kc);
        edges[{ka, kc}].push_back(key(mesh.positions[mesh.indices[a]]) == ka ? std::pair{a, c} : std::pair{c, a});
      }
    }
    for (const auto& [edge, users] : edges) {
      if (users.size() != 2) continue;
      const auto [a0, a1] = users[0];
      const auto [b0, b1] = users[1];
      if (length2d(uv[a0] - uv[b0]) < 1e-6f && length2d(uv[a1] - uv[b1]) < 1e-6f) continue;  // same chart
      // Across a crease (the box's edges) W itself jumps: the two faces see different halves of
      // the world. Only seams across smooth surface can be held to continuity.
      const auto face_normal = [&](size_t corner) {
        const size_t t = corner / 3;
        return normalize(cross(mesh.positions[mesh.indices[3 * t + 1]] - mesh.positions[mesh.indices[3 * t]],
                               mesh.positions[mesh.indices[3 * t + 2]] - mesh.positions[mesh.indices[3 * t]]));
      };
      if (dot(face_normal(a0), face_normal(b0)) < std::cos(30.0f * 3.14159265f / 180.0f)) continue;      ++seams;
      for (float s : {0.2f, 0.4f, 0.6f, 0.8f}) {
        const Vec2 ua = uv[a0] * (1 - s) + uv[a1] * s, ub = uv[b0] * (1 - s) + uv[b1] * s;
        const Rgb va = lightmap_lookup(lightmap, "obscurance", ua), vb = lightmap_lookup(lightmap, "obscurance", ub);
        const double jump = std::fabs(double(va.luminance()) - vb.luminance());
        // Inside the same chart: one texel across, towards the triangle's third corner.
        const size_t third = 3 * (a0 / 3) + (3 - a0 % 3 - a1 % 3) % 3;
        const Vec2 towards = uv[third] - ua;
        const Vec2 step = towards * (texel / std::max(length2d(towards), 1e-9f));
        const Rgb vi = lightmap_lookup(lightmap, "obscurance", ua + step);
        const double inside = std::fabs(double(va.luminance()) - vi.luminance());
        seam2 += jump * jump;
        inside2 += inside * inside;
        worst = std::max(worst, jump);
        ++samples;
      }
    }
  }
  ASSERT_GT(seams, 10u) << "the sphere must have chart seams";
  const double seam_rms = std::sqrt(seam2 / samples), inside_rms = std::sqrt(inside2 / samples);
  EXPECT_LT(seam_rms, 2.0 * inside_rms + 1e-4) << "seams are rougher than the charts' own texel-to-texel noise";
  EXPECT_LT(worst, 8.0 * inside_rms + 1e-4);
  // The comparison means something only if the charts' noise is small against the signal.
  EXPECT_LT(inside_rms, 0.05);
}

// The inside-geometry probe exists for texels like these: a box standing on the floor hides the
// floor's texels under it, whose rays all meet the box's inside. Those are invalid; the floor
// around the box (one texel clear of its footprint, where a texel's square cannot reach under
// it) is valid.
TEST(AtlasBake, TexelsUnderABoxStandingOnTheFloorAreInvalid) {
  Scene scene;
  scene.source = "test:box-on-floor";
  Material white;
  const uint32_t mat = scene.add_material(white);
  scene.objects.push_back({"floor", make_quad({-1, 0, 1}, {2, 0, 0}, {0, 0, -2}), mat});
  scene.objects.push_back({"box", make_box({-0.3f, 0, -0.3f}, {0.3f, 0.5f, 0.3f}), mat});
  BakeSettings settings;
  settings.target = BakeTarget::Atlas;
  settings.atlas.resolution = 64;
  settings.atlas.uv_set = "0";  // the quad's own uvs: texel (x, y) is at a known floor point
  settings.rays = 8;
  settings.objects = {"floor"};
  const Baked b = bake(scene, settings);
  const float texel = 2.0f / 64;
  size_t under = 0, around = 0;
  for (size_t i = 0; i < b.values.size(); ++i) {
    const Vec3 p = b.elements.elements[i].position;
    const float inset = std::max(std::fabs(p.x), std::fabs(p.z)) - 0.3f;  // < 0: under the box
    if (inset < -1.5f * texel) {
      EXPECT_EQ(b.values.valid[i], 0) << "under the box at " << p.x << ", " << p.z;
      ++under;
    } else if (inset > 1.5f * texel) {
      EXPECT_EQ(b.values.valid[i], 1) << "beside the box at " << p.x << ", " << p.z;
      ++around;
    }
  }
  EXPECT_GT(under, 200u);
  EXPECT_GT(around, 2000u);
}

// A two-sided card is inside nothing: a texel of builtin:plant's alpha-cut leaf cards is invalid
// only where the card really is inside geometry, at its base inside the stem (a box of half-width
// 0.012 around the y axis, the leaves starting 0.01 from the axis), whichever way the cards, the
// wall and the other leaves face.
TEST(AtlasBake, AlphaCutLeafCardsAreInsideNothing) {
  const Scene scene = *make_builtin_scene("plant");
  BakeSettings settings;
  settings.target = BakeTarget::Atlas;
  settings.atlas.resolution = 256;
  settings.rays = 4;
  settings.objects = {"leaves"};
  const Baked b = bake(scene, settings);
  ASSERT_GT(b.values.size(), 5000u);
  size_t invalid = 0, in_stem = 0, wrong = 0;
  for (size_t i = 0; i < b.values.size(); ++i) {
    const Vec3 p = b.elements.elements[i].position;
    const float outside = std::max(std::fabs(p.x), std::fabs(p.z)) - 0.012f;  // < 0: inside the stem
    invalid += b.values.valid[i] ? 0 : 1;
    if (std::fabs(outside) < 2e-4f) continue;  // on the stem's surface: either
    in_stem += outside < 0;
    if ((b.values.valid[i] == 0) != (outside < 0)) {
      if (++wrong <= 5) ADD_FAILURE() << "texel " << i << " at " << p.x << ", " << p.y << ", " << p.z << ": "
                                      << (outside < 0 ? "valid inside the stem" : "invalid outside the stem");
    }
  }
  std::printf("%zu of %zu leaf texels invalid, %zu inside the stem\n", invalid, b.values.size(), in_stem);
  EXPECT_EQ(wrong, 0u) << "of " << b.values.size() << " leaf texels (" << invalid << " invalid, "
                       << 100.0 * invalid / b.values.size() << " %)";
  EXPECT_GT(in_stem, 0u) << "the test must see the texels that are inside";
}

}  // namespace
}  // namespace obscura
