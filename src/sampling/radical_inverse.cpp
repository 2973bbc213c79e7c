#include "sampling/radical_inverse.h"

#include "sampling/unit_interval.h"

namespace obscura {

double radical_inverse(uint32_t base, uint64_t index) {
  if (base == 2) {
    // Bit reversal is exact: a 64-bit reversal scaled by 2^-64.
    uint64_t x = index;
    x = ((x >> 1) & 0x5555555555555555ull) | ((x & 0x5555555555555555ull) << 1);
    x = ((x >> 2) & 0x3333333333333333ull) | ((x & 0x3333333333333333ull) << 2);
    x = ((x >> 4) & 0x0f0f0f0f0f0f0f0full) | ((x & 0x0f0f0f0f0f0f0f0full) << 4);
    x = ((x >> 8) & 0x00ff00ff00ff00ffull) | ((x & 0x00ff00ff00ff00ffull) << 8);
    x = ((x >> 16) & 0x0000ffff0000ffffull) | ((x & 0x0000ffff0000ffffull) << 16);
    x = (x >> 32) | (x << 32);
    return static_cast<double>(x >> 11) * 0x1p-53;  // top 53 bits: exact in a double, < 1
  }
  // Accumulate the mirrored digits as an integer and scale once, to avoid summing rounding errors.
  const double inv_base = 1.0 / base;
  uint64_t reversed = 0;
  double scale = 1.0;
  while (index > 0 && reversed < (uint64_t{1} << 52)) {
    reversed = reversed * base + index % base;
    index /= base;
    scale *= inv_base;
  }
  return std::min(static_cast<double>(reversed) * scale, 1.0 - 0x1p-53);
}

Vec2 halton_point(uint64_t index, Vec2 offset) {
  return {rotate_unit(radical_inverse(2, index), offset.x), rotate_unit(radical_inverse(3, index), offset.y)};
}

}  // namespace obscura
