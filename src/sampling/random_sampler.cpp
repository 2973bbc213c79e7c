#include "sampling/random_sampler.h"

#include "sampling/hash.h"

namespace obscura {

Vec2 RandomSampler::get_2d(uint64_t element, uint32_t index, uint32_t dim) const {
  const uint64_t h = hash_combine(slot(element, index, dim, false).key, index);
  return {hash_to_float(hash_combine(h, 0)), hash_to_float(hash_combine(h, 1))};
}

float RandomSampler::sample_1d(uint64_t element, uint32_t index, uint32_t dim) const {
  return hash_to_float(hash_combine(slot(element, index, dim, true).key, index));
}

}  // namespace obscura
