// Structural checks on meshes shared by the geometry and scene tests.
#pragma once

#include <map>
#include <tuple>

#include "geometry/triangle_mesh.h"

namespace obscura::testing {

// Closed and consistently wound: each directed edge appears once and its reverse once, with
// vertices matched by position (so seams with duplicated vertices still count as closed).
inline bool is_watertight(const TriangleMesh& m) {
  using Key = std::tuple<float, float, float, float, float, float>;
  std::map<Key, int> edges;
  for (size_t t = 0; t < m.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec3 a = m.positions[m.indices[3 * t + k]], b = m.positions[m.indices[3 * t + (k + 1) % 3]];
      ++edges[{a.x, a.y, a.z, b.x, b.y, b.z}];
    }
  for (const auto& [e, count] : edges) {
    const auto& [ax, ay, az, bx, by, bz] = e;
    const auto reverse = edges.find({bx, by, bz, ax, ay, az});
    if (count != 1 || reverse == edges.end() || reverse->second != 1) return false;
  }
  return true;
}

}  // namespace obscura::testing
