// "random": independent uniforms per (seed, element, index, dim); the baseline of section 4.5.
#pragma once

#include "sampling/sampler.h"

namespace obscura {

class RandomSampler final : public Sampler {
 public:
  RandomSampler(uint32_t count, uint64_t seed) : Sampler(count, seed) {}
  const char* name() const override { return "random"; }
  Vec2 get_2d(uint64_t element, uint32_t index, uint32_t dim) const override;

 private:
  float sample_1d(uint64_t element, uint32_t index, uint32_t dim) const override;
};

}  // namespace obscura
