// Scenes with closed-form obscurances, built in code so the tests need no files.
#pragma once

#include "geometry/primitives.h"
#include "scene/scene.h"

namespace obscura::testing {

// A square plane of half-size `half` at height `h` above the origin, facing down (-y), with
// diffuse reflectivity `r`. For rays limited to dmax < half it is an infinite parallel plane.
inline Scene plane_above(float h, Rgb r, float half = 100.0f) {
  Scene s;
  s.source = "test:plane-above";
  Material m;
  m.name = "plane";
  m.color = r;
  const uint32_t mat = s.add_material(m);
  // cross(+x, +z) = -y: the quad faces the point below it.
  s.objects.push_back({"plane", make_quad({-half, h, -half}, {2 * half, 0, 0}, {0, 0, 2 * half}), mat});
  return s;
}

// Adds a pane of index 1 (no Fresnel reflection, no bending) of half-size `half` between y = 0.2
// and 0.21: a thin closed slab of two quads, the lower facing down, the upper up, so rays going up
// enter and leave it. Returns the pane's material index.
inline uint32_t add_index_one_pane(Scene& s, float half = 100.0f) {
  Material pane;
  pane.name = "pane";
  pane.diffuse = 0;
  pane.transparent = 1;
  pane.ior = 1.0f;
  const uint32_t p = s.add_material(pane);
  s.objects.push_back({"pane_lower", make_quad({-half, 0.2f, -half}, {2 * half, 0, 0}, {0, 0, 2 * half}), p});
  s.objects.push_back({"pane_upper", make_quad({-half, 0.21f, -half}, {0, 0, 2 * half}, {2 * half, 0, 0}), p});
  return p;
}

// The inside of a sphere of radius `radius` centred at the origin, reflectivity `r`.
inline Scene sphere_inside(float radius, Rgb r, int segments = 512) {
  Scene s;
  s.source = "test:sphere-inside";
  Material m;
  m.name = "sphere";
  m.color = r;
  const uint32_t mat = s.add_material(m);
  s.objects.push_back({"sphere", make_sphere({0, 0, 0}, radius, segments, segments / 2, true), mat});
  return s;
}

// A square glossy plane of half-size `half` at y = 0 facing up (+y): the normalised Phong lobe
// alone (geometry/phong_lobe.h), reflectance `ks`, exponent `exponent`.
inline Scene glossy_plane(Rgb ks, float exponent, float half = 10.0f) {
  Scene s;
  s.source = "test:glossy-plane";
  Material m;
  m.name = "glossy";
  m.diffuse = 0;
  m.glossy = 1;
  m.glossy_color = ks;
  m.glossy_exponent = exponent;
  const uint32_t mat = s.add_material(m);
  s.objects.push_back({"plane", make_quad({-half, 0, -half}, {0, 0, 2 * half}, {2 * half, 0, 0}), mat});
  return s;
}

// An n x n vertex grid over [-s, s]^2 at y = 0 facing up: a floor whose vertices are bake elements.
inline TriangleMesh floor_grid(int n, float s) {
  TriangleMesh m;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m.positions.push_back({-s + 2 * s * j / (n - 1), 0, -s + 2 * s * i / (n - 1)});
  for (int i = 0; i + 1 < n; ++i) {
    for (int j = 0; j + 1 < n; ++j) {
      const uint32_t a = i * n + j, b = a + 1, c = a + n, d = c + 1;
      m.indices.insert(m.indices.end(), {a, c, b, b, c, d});  // cross(c - a, b - a) = cross(+z, +x) = +y
    }
  }
  return m;
}

}  // namespace obscura::testing
