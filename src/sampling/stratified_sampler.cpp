#include "sampling/stratified_sampler.h"

#include <vector>

#include "sampling/hash.h"
#include "sampling/permutation.h"
#include "sampling/unit_interval.h"

namespace obscura {

Vec2 StratifiedSampler::get_2d(uint64_t element, uint32_t index, uint32_t dim) const {
  const Slot s = slot(element, index, dim, false);
  const uint64_t key = s.round_key();
  const uint32_t cell = permute_index(s.local, count(), hash_combine(key, 2));
  const uint64_t jitter = hash_combine(hash_combine(key, 3), cell);
  const double xi1 = hash_to_float(hash_combine(jitter, 0)), xi2 = hash_to_float(hash_combine(jitter, 1));
  return {to_unit_float((cell % shape_.n1 + xi1) / shape_.n1), to_unit_float((cell / shape_.n1 + xi2) / shape_.n2)};
}

float StratifiedSampler::sample_1d(uint64_t element, uint32_t index, uint32_t dim) const {
  const Slot s = slot(element, index, dim, true);
  const uint64_t key = s.round_key();
  const uint32_t cell = permute_index(s.local, count(), hash_combine(key, 2));
  const double xi = hash_to_float(hash_combine(hash_combine(key, 3), cell));
  return to_unit_float((cell + xi) / count());
}

void StratifiedSampler::get_2d_set(uint64_t element, uint32_t dim, Vec2* out) const {
  const uint64_t key = slot(element, 0, dim, false).round_key();
  const Permutation perm(count(), hash_combine(key, 2));
  const uint64_t jitter_key = hash_combine(key, 3);
  for (uint32_t i = 0; i < count(); ++i) {
    const uint32_t cell = perm[i];
    const uint64_t jitter = hash_combine(jitter_key, cell);
    const double xi1 = hash_to_float(hash_combine(jitter, 0)), xi2 = hash_to_float(hash_combine(jitter, 1));
    out[i] = {to_unit_float((cell % shape_.n1 + xi1) / shape_.n1), to_unit_float((cell / shape_.n1 + xi2) / shape_.n2)};
  }
}

void StratifiedSampler::get_2d_unordered_set(uint64_t element, uint32_t dim, Vec2* out) const {
  const uint64_t key = slot(element, 0, dim, false).round_key();
  const uint64_t jitter_key = hash_combine(key, 3);
  for (uint32_t cell = 0; cell < count(); ++cell) {
    const uint64_t jitter = hash_combine(jitter_key, cell);
    const double xi1 = hash_to_float(hash_combine(jitter, 0)), xi2 = hash_to_float(hash_combine(jitter, 1));
    out[cell] = {to_unit_float((cell % shape_.n1 + xi1) / shape_.n1), to_unit_float((cell / shape_.n1 + xi2) / shape_.n2)};
  }
}

}  // namespace obscura
