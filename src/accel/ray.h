// Rays and the surface data of their hits.
#pragma once

#include <cstdint>
#include <limits>

#include "core/vec.h"

namespace obscura {

struct Ray {
  Vec3 origin;
  Vec3 direction;  // unit length: distances along the ray are world distances (ρ needs them)
  float tmax = std::numeric_limits<float>::infinity();
};

// What Embree returns: enough to find the surface, cheap to keep per hit for reuse between frames.
struct Hit {
  float t = 0;
  uint32_t object = 0;    // index into the scene's objects
  uint32_t triangle = 0;  // index into that object's triangles
  float b1 = 0, b2 = 0;   // barycentric weights of vertices 1 and 2
};

// The shading frame at a hit, computed from a Hit on demand.
struct SurfacePoint {
  Vec3 position;
  Vec3 geometric_normal;  // unit, on the side the ray came from
  Vec3 shading_normal;    // unit, interpolated, on the same side as geometric_normal
  Vec2 uv;
  uint32_t material = 0;
  uint32_t object = 0, triangle = 0;
  bool front_face = true;  // the ray hit the side the triangle's winding faces
};

}  // namespace obscura
