// Orthonormal frame around a unit normal, for turning local hemisphere samples into world space.
#pragma once

#include "core/vec.h"

namespace obscura {

struct Frame {
  Vec3 t, b, n;

  // Branchless construction (Duff et al. 2017, "Building an Orthonormal Basis, Revisited").
  explicit Frame(Vec3 normal) : n(normal) {
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float c = n.x * n.y * a;
    t = {1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x};
    b = {c, sign + n.y * n.y * a, -n.y};
  }
  Vec3 to_world(Vec3 local) const { return t * local.x + b * local.y + n * local.z; }
  Vec3 to_local(Vec3 w) const { return {dot(w, t), dot(w, b), dot(w, n)}; }
};

}  // namespace obscura
