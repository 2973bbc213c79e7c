// "systematic" (dissertation eq 4.8): the n1 x n2 grid shifted by ONE random offset per
// (seed, element, dim), so all points of an element share their position inside their cell.
// Sample indices are mapped to cells through a seeded permutation per (seed, element, dim):
// otherwise index i would sit in the same cell in every dimension (pixel position and direction
// would both stride the grid together), correlating dimensions.
#pragma once

#include "sampling/grid.h"
#include "sampling/sampler.h"

namespace obscura {

class SystematicSampler final : public Sampler {
 public:
  SystematicSampler(uint32_t count, uint64_t seed) : Sampler(count, seed), shape_(grid_shape(count)) {}
  const char* name() const override { return "systematic"; }
  GridShape shape() const { return shape_; }
  Vec2 get_2d(uint64_t element, uint32_t index, uint32_t dim) const override;
  void get_2d_set(uint64_t element, uint32_t dim, Vec2* out) const override;
  // The same cells in grid order: no permutation to build (for n > 64 it costs more than the rays).
  void get_2d_unordered_set(uint64_t element, uint32_t dim, Vec2* out) const override;

 private:
  // 1-D: the count strata of [0,1) shifted by one offset.
  float sample_1d(uint64_t element, uint32_t index, uint32_t dim) const override;

  GridShape shape_;
};

}  // namespace obscura
