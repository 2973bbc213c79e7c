#include "sampling/cosine_directions.h"

#include "sampling/warp.h"

namespace obscura {

[[gnu::target_clones("avx512f", "avx2", "default")]] void cosine_directions(const Frame& frame, const Vec2* u,
                                                                              uint32_t n, float* x, float* y,
                                                                              float* z) {
  for (uint32_t k = 0; k < n; ++k) {
    const Vec3 d = frame.to_world(cosine_hemisphere(u[k]));
    x[k] = d.x, y[k] = d.y, z[k] = d.z;
  }
}

}  // namespace obscura
