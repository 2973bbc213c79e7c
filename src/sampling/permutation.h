// Seeded random permutation of [0, n), evaluated one index at a time without storing a table.
#pragma once

#include <cstdint>
#include <vector>

namespace obscura {

// Returns the image of `i` (< n) under a bijection of [0, n) chosen by `key`.
// n <= 64 (the usual sample counts): a Fisher-Yates shuffle driven by hashes of (key, step),
// stopped once position i is final, so the permutation is uniformly distributed over keys.
// Larger n: a keyed Feistel network on the next power of two (each round xors one half of the
// bits with a hash of the other half, which is invertible) plus cycle-walking (images outside
// [0, n) are mapped again until they fall inside, which keeps it a bijection of [0, n)). Feistel
// networks on a few bits need many rounds to look random, hence the shuffle for small n.
// The whole permutation at once: out[i] == permute_index(i, n, key) for i < n, in O(n) for the
// shuffled sizes instead of O(n^2).
void permute_all(uint32_t n, uint64_t key, uint32_t* out);

// permute_all's result, kept on the stack for the usual small sizes.
class Permutation {
 public:
  Permutation(uint32_t n, uint64_t key) : large_(n > kSmall ? n : 0) {
    data_ = n > kSmall ? large_.data() : small_;
    permute_all(n, key, data_);
  }
  Permutation(const Permutation&) = delete;
  Permutation& operator=(const Permutation&) = delete;
  uint32_t operator[](uint32_t i) const { return data_[i]; }

 private:
  static constexpr uint32_t kSmall = 256;
  uint32_t small_[kSmall];
  std::vector<uint32_t> large_;
  uint32_t* data_;
};

uint32_t permute_index(uint32_t i, uint32_t n, uint64_t key);

}  // namespace obscura
