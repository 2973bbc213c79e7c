// Cosine-distributed directions for a whole sample set at once, one coordinate per array: the
// per-ray arithmetic of every ambient-occlusion and obscurance estimate. One coordinate per array
// lets the loop vectorise fully; it is also compiled for AVX2 and AVX-512 and picked by the CPU at
// load time. Floating-point contraction is off for the whole build (CMakeLists.txt), so every
// version gives the same bits as frame.to_world(cosine_hemisphere(u[k])) one by one.
#pragma once

#include <cstdint>

#include "core/frame.h"

namespace obscura {

// x[k], y[k], z[k] = frame.to_world(cosine_hemisphere(u[k])) for k < n.
void cosine_directions(const Frame& frame, const Vec2* u, uint32_t n, float* x, float* y, float* z);

}  // namespace obscura
