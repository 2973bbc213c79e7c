// The n1 x n2 grid of the systematic and stratified samplers (dissertation eqs 4.8, 4.9).
#pragma once

#include <cstdint>

namespace obscura {

struct GridShape {
  uint32_t n1 = 1;  // columns, along the first coordinate (longitude phi for hemisphere samples)
  uint32_t n2 = 1;  // rows, along the second coordinate (latitude, sin^2 theta)
};

// The factorisation n1 * n2 == count closest to square, with n1 >= n2: n2 is the largest divisor
// of count not above sqrt(count). Prime counts become count x 1, i.e. stratified in phi only,
// which at least spreads the directions all around the normal.
constexpr GridShape grid_shape(uint32_t count) {
  if (count == 0) return {0, 0};
  uint32_t n2 = 1;
  for (uint32_t d = 1; uint64_t{d} * d <= count; ++d)
    if (count % d == 0) n2 = d;
  return {count / n2, n2};
}

}  // namespace obscura
