#include "sampling/permutation.h"

#include <numeric>
#include <utility>

#include "sampling/hash.h"

namespace obscura {

namespace {

constexpr uint32_t kShuffleMax = 64;
// With at least 3 bits per half, 8 rounds show no structure in pair statistics (tested).
constexpr int kFeistelRounds = 8;

uint32_t shuffle_index(uint32_t i, uint32_t n, uint64_t key) {
  uint8_t a[kShuffleMax];
  std::iota(a, a + n, uint8_t{0});
  // Steps run from the top; step j fixes position j for good, so stop at j == i.
  for (uint32_t j = n - 1;; --j) {
    const uint64_t r = (uint64_t{static_cast<uint32_t>(hash_combine(key, j))} * (j + 1)) >> 32;  // in [0, j]
    std::swap(a[j], a[r]);
    if (j == i) return a[i];
  }
}

uint32_t feistel_index(uint32_t i, uint32_t n, uint64_t key) {
  uint32_t bits = 0;
  while ((uint64_t{1} << bits) < n) ++bits;
  const uint32_t lo_bits = bits / 2;  // the high half gets the odd bit
  const uint64_t lo_mask = (uint64_t{1} << lo_bits) - 1, hi_mask = (uint64_t{1} << (bits - lo_bits)) - 1;
  uint64_t round_keys[kFeistelRounds];
  for (int r = 0; r < kFeistelRounds; ++r) round_keys[r] = hash_combine(key, r);

  uint64_t x = i;
  // Terminates: the walk follows the cycle through i, which comes back into [0, n) at the latest
  // at i itself; more than half of [0, 2^bits) lies in [0, n), so fewer than two passes are expected.
  do {
    uint64_t hi = x >> lo_bits, lo = x & lo_mask;
    for (int r = 0; r < kFeistelRounds; ++r) {
      if (r % 2 == 0)
        hi ^= hash_combine(round_keys[r], lo) & hi_mask;
      else
        lo ^= hash_combine(round_keys[r], hi) & lo_mask;
    }
    x = (hi << lo_bits) | lo;
  } while (x >= n);
  return static_cast<uint32_t>(x);
}

}  // namespace

void permute_all(uint32_t n, uint64_t key, uint32_t* out) {
  if (n <= 1) {
    if (n == 1) out[0] = 0;
    return;
  }
  if (n > kShuffleMax) {
    for (uint32_t i = 0; i < n; ++i) out[i] = feistel_index(i, n, key);
    return;
  }
  // One full run of the shuffle: position j is final after step j, as shuffle_index relies on.
  uint8_t a[kShuffleMax];
  std::iota(a, a + n, uint8_t{0});
  for (uint32_t j = n - 1;; --j) {
    const uint64_t r = (uint64_t{static_cast<uint32_t>(hash_combine(key, j))} * (j + 1)) >> 32;
    std::swap(a[j], a[r]);
    out[j] = a[j];
    if (j == 0) break;
  }
}

uint32_t permute_index(uint32_t i, uint32_t n, uint64_t key) {
  if (n <= 1) return 0;
  return n <= kShuffleMax ? shuffle_index(i, n, key) : feistel_index(i, n, key);
}

}  // namespace obscura
