// Van der Corput radical inverse and the 2-D Halton point (bases 2 and 3).
#pragma once

#include <cstdint>

#include "core/vec.h"

namespace obscura {

// Mirrors the base-`base` digits of `index` about the radix point, as a double in [0,1).
double radical_inverse(uint32_t base, uint64_t index);

// Halton point `index` (bases 2, 3) rotated by `offset` mod 1 (Cranley-Patterson). With a zero
// offset it is the plain Halton point.
Vec2 halton_point(uint64_t index, Vec2 offset);

}  // namespace obscura
