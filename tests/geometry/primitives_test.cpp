// Primitive meshes: exact areas, normals that agree with the winding, closed spheres.
#include "geometry/primitives.h"

#include <gtest/gtest.h>

#include "support/mesh_checks.h"

#include <cmath>
#include <map>
#include <tuple>

namespace obscura {
namespace {

constexpr double kPi = 3.14159265358979323846;

Vec3 geometric_normal(const TriangleMesh& m, size_t t) {
  const Vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]], c = m.positions[m.indices[3 * t + 2]];
  return normalize(cross(b - a, c - a));
}

Vec3 triangle_center(const TriangleMesh& m, size_t t) {
  return (m.positions[m.indices[3 * t]] + m.positions[m.indices[3 * t + 1]] + m.positions[m.indices[3 * t + 2]]) / 3.0f;
}

// Every shading normal of every triangle lies on the front side of the winding.
void expect_normals_agree_with_winding(const TriangleMesh& m, float min_cos) {
  ASSERT_EQ(m.normals.size(), m.positions.size());
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const Vec3 g = geometric_normal(m, t);
    for (int k = 0; k < 3; ++k) EXPECT_GT(dot(g, m.normals[m.indices[3 * t + k]]), min_cos) << "triangle " << t;
  }
}

// Each directed edge appears once and its reverse once: closed and consistently wound. Vertices
// are matched by position, since seams and poles duplicate vertices for their uvs.
using obscura::testing::is_watertight;

TEST(Quad, AreaNormalAndUvs) {
  const TriangleMesh q = make_quad({1, 2, 3}, {2, 0, 0}, {0, 0, -3});
  EXPECT_EQ(q.triangle_count(), 2u);
  EXPECT_DOUBLE_EQ(q.area(), 6.0);
  const Vec3 expected = normalize(cross(Vec3(2, 0, 0), Vec3(0, 0, -3)));  // +y
  EXPECT_FLOAT_EQ(expected.y, 1.0f);
  for (Vec3 n : q.normals) EXPECT_EQ(n, expected);
  expect_normals_agree_with_winding(q, 0.9999f);
  ASSERT_EQ(q.uvs.size(), 4u);
  EXPECT_EQ(q.positions[0], Vec3(1, 2, 3));
  EXPECT_FLOAT_EQ(q.uvs[2].x, 1.0f);
  EXPECT_FLOAT_EQ(q.uvs[2].y, 1.0f);
}

TEST(Quad, SkewedParallelogramArea) {
  const TriangleMesh q = make_quad({0, 0, 0}, {3, 0, 0}, {1, 2, 0});
  EXPECT_DOUBLE_EQ(q.area(), 6.0);
  EXPECT_FLOAT_EQ(q.normals[0].z, 1.0f);
}

TEST(Box, AreaOutwardNormalsClosed) {
  const Vec3 lo(-1, 0, 2), hi(2, 1, 4.5f);
  const TriangleMesh b = make_box(lo, hi);
  EXPECT_EQ(b.positions.size(), 24u);
  EXPECT_EQ(b.triangle_count(), 12u);
  EXPECT_DOUBLE_EQ(b.area(), 2.0 * (3 * 1 + 3 * 2.5 + 1 * 2.5));
  expect_normals_agree_with_winding(b, 0.9999f);
  const Vec3 center = (lo + hi) * 0.5f;
  for (size_t t = 0; t < b.triangle_count(); ++t)
    EXPECT_GT(dot(geometric_normal(b, t), triangle_center(b, t) - center), 0) << "triangle " << t;
  EXPECT_TRUE(is_watertight(b));
  const Bounds3 bounds = b.bounds();
  EXPECT_EQ(bounds.lo, lo);
  EXPECT_EQ(bounds.hi, hi);
}

TEST(Sphere, AreaConvergesFromBelow) {
  const float r = 2.0f;
  const double exact = 4 * kPi * r * r;
  double previous_error = 0;
  for (int n : {8, 16, 32, 64, 128}) {
    const TriangleMesh s = make_sphere({1, -1, 0.5f}, r, 2 * n, n);
    const double error = (exact - s.area()) / exact;
    EXPECT_GT(error, 0) << n;  // inscribed polyhedron
    // Flat facets between rings and meridians spaced pi/n lose about (pi/n)^2 / 6 of the area.
    EXPECT_LT(error, 0.25 * (kPi / n) * (kPi / n)) << n;
    if (previous_error > 0) EXPECT_NEAR(previous_error / error, 4.0, 0.5) << n;  // second order
    previous_error = error;
  }
}

TEST(Sphere, NormalsRadialAndAgreeWithWinding) {
  const Vec3 c(0.5f, 2, -1);
  const TriangleMesh s = make_sphere(c, 3, 24, 12);
  EXPECT_EQ(s.triangle_count(), 2u * 24 * 12 - 2 * 24);
  for (size_t i = 0; i < s.positions.size(); ++i) {
    EXPECT_NEAR(length(s.positions[i] - c), 3.0f, 1e-5f);
    EXPECT_NEAR(dot(s.normals[i], normalize(s.positions[i] - c)), 1.0f, 1e-5f);
  }
  expect_normals_agree_with_winding(s, 0.9f);
  for (size_t t = 0; t < s.triangle_count(); ++t) EXPECT_GT(dot(geometric_normal(s, t), triangle_center(s, t) - c), 0);
  EXPECT_EQ(s.uvs.size(), s.positions.size());
}

TEST(Sphere, InwardFlipsWindingAndNormals) {
  const TriangleMesh s = make_sphere({0, 0, 0}, 1, 16, 8, /*inward=*/true);
  expect_normals_agree_with_winding(s, 0.9f);
  for (size_t t = 0; t < s.triangle_count(); ++t) EXPECT_LT(dot(geometric_normal(s, t), triangle_center(s, t)), 0);
  EXPECT_TRUE(is_watertight(s));
}

TEST(Sphere, ClosedAndClampsSegments) {
  EXPECT_TRUE(is_watertight(make_sphere({0, 0, 0}, 1, 64, 32)));
  EXPECT_TRUE(is_watertight(make_sphere({3, 1, 2}, 0.25f, 7, 5)));
  const TriangleMesh tiny = make_sphere({0, 0, 0}, 1, 1, 1);  // raised to 3 x 2
  EXPECT_EQ(tiny.triangle_count(), 6u);
  EXPECT_TRUE(is_watertight(tiny));
}

// A cylinder of radius r and height h as a lathe (closed by its caps): watertight, facing out,
// its volume (divergence theorem) close to pi r^2 h, normals on the front of the winding.
TEST(Lathe, ClosedCylinderFacesOutwards) {
  const float r = 0.5f, h = 2.0f;
  const TriangleMesh m = make_lathe({1, 2, 3}, {{0, 0}, {r, 0}, {r, h}, {0, h}}, 256);
  EXPECT_TRUE(is_watertight(m));
  double volume = 0;
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const Vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
               c = m.positions[m.indices[3 * t + 2]];
    volume += dot(a, cross(b, c)) / 6.0;
  }
  // The inscribed 256-gon loses a fraction 1 - sin(2pi/n) n / (2pi) ~ 1e-4 of the area.
  EXPECT_NEAR(volume, kPi * r * r * h, 2e-4 * kPi * r * r * h);
  EXPECT_GT(volume, 0) << "positive volume: the winding faces out";
  expect_normals_agree_with_winding(m, -0.8f);  // averaged at the rims, so loosely
}

// A hollow profile (up the outside, down the inside) is closed, and the inner wall faces the axis.
TEST(Lathe, HollowProfileInnerWallFacesTheAxis) {
  const TriangleMesh m = make_lathe({0, 0, 0}, {{0, 0}, {1, 0}, {1, 1}, {0.8f, 1}, {0.8f, 0.2f}, {0, 0.2f}}, 64);
  EXPECT_TRUE(is_watertight(m));
  bool found_inner = false;
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const Vec3 c = triangle_center(m, t);
    const float radial = std::sqrt(c.x * c.x + c.z * c.z);
    if (radial < 0.75f || radial > 0.801f || c.y < 0.3f || c.y > 0.9f) continue;
    found_inner = true;
    EXPECT_LT(dot(geometric_normal(m, t), Vec3(c.x, 0, c.z) / radial), -0.9f) << "triangle " << t;
  }
  EXPECT_TRUE(found_inner);
}

}  // namespace
}  // namespace obscura
