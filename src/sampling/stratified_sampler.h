// "stratified" (dissertation eq 4.9): one independently jittered point in each cell of the
// n1 x n2 grid. Indices go to cells through a seeded permutation per (seed, element, dim), for the
// same reason as in the systematic sampler: different dimensions of one index must not share cells.
#pragma once

#include "sampling/grid.h"
#include "sampling/sampler.h"

namespace obscura {

class StratifiedSampler final : public Sampler {
 public:
  StratifiedSampler(uint32_t count, uint64_t seed) : Sampler(count, seed), shape_(grid_shape(count)) {}
  const char* name() const override { return "stratified"; }
  GridShape shape() const { return shape_; }
  Vec2 get_2d(uint64_t element, uint32_t index, uint32_t dim) const override;
  void get_2d_set(uint64_t element, uint32_t dim, Vec2* out) const override;
  // The same cells in grid order: no permutation to build (for n > 64 it costs more than the rays).
  void get_2d_unordered_set(uint64_t element, uint32_t dim, Vec2* out) const override;

 private:
  // 1-D: one jittered point in each of the count strata of [0,1).
  float sample_1d(uint64_t element, uint32_t index, uint32_t dim) const override;

  GridShape shape_;
};

}  // namespace obscura
