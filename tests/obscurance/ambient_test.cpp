// Rave (eq. 3.4) and IA (eq. 3.3, 4.2) on scenes whose sums can be done by hand.
#include <gtest/gtest.h>

#include "geometry/primitives.h"
#include "obscurance/ambient.h"

namespace obscura {
namespace {

Scene two_quads() {
  Scene s;
  Material a, b;
  a.color = Rgb(0.2f, 0.4f, 0.6f);
  b.color = Rgb(0.6f, 0.4f, 0.2f);
  b.emission = Rgb(10.0f, 5.0f, 1.0f);
  const uint32_t ma = s.add_material(a), mb = s.add_material(b);
  s.objects.push_back({"a", make_quad({0, 0, 0}, {3, 0, 0}, {0, 0, 1}), ma});  // area 3
  s.objects.push_back({"b", make_quad({0, 1, 0}, {1, 0, 0}, {0, 0, 1}), mb});  // area 1
  return s;
}

TEST(Ambient, AreaWeightedReflectivityAndIntensity) {
  const Scene s = two_quads();
  const AmbientTerm cb = compute_ambient(s, true), plain = compute_ambient(s, false);
  EXPECT_NEAR(cb.total_area, 4.0, 1e-6);
  const Rgb rave((3 * 0.2f + 0.6f) / 4, 0.4f, (3 * 0.6f + 0.2f) / 4);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(cb.average_reflectivity[c], rave[c], 1e-6);
    const double emitted = s.materials[1].emission[c] * 1.0;  // area 1
    EXPECT_NEAR(cb.ambient_intensity[c], emitted / 4.0 / (1 - rave[c]), 1e-5);                 // eq. 4.2
    EXPECT_NEAR(plain.ambient_intensity[c], rave[c] * emitted / 4.0 / (1 - rave[c]), 1e-5);  // eq. 3.3
  }
}

TEST(Ambient, PointLightsCountTheirFlux) {
  Scene s = two_quads();
  s.materials[1].emission = Rgb(0.0f);
  s.point_lights.push_back({{0, 2, 0}, Rgb(1.0f)});
  const AmbientTerm a = compute_ambient(s, true);
  EXPECT_NEAR(a.emitted.r, 4.0, 1e-6);  // flux 4 pi I, over pi
}

TEST(Ambient, ReflectivityOfOneStaysFinite) {
  Scene s = two_quads();
  s.materials[0].color = Rgb(1.0f);
  s.materials[1].color = Rgb(1.0f);
  const AmbientTerm a = compute_ambient(s, true);
  EXPECT_TRUE(a.clamped);
  EXPECT_TRUE(a.ambient_intensity.is_finite());
}

}  // namespace
}  // namespace obscura
