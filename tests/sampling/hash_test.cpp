// Hashing and the seeded index permutation.
#include "sampling/hash.h"

#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "sampling/chi2.h"
#include "sampling/permutation.h"

namespace obscura {
namespace {

TEST(Hash, FloatRange) {
  EXPECT_EQ(hash_to_float(0), 0.0f);
  EXPECT_LT(hash_to_float(~uint64_t{0}), 1.0f);
  EXPECT_EQ(hash_to_float(~uint64_t{0}), 1.0f - 0x1p-24f);
  for (uint64_t i = 0; i < 100000; ++i) {
    const float f = hash_to_float(mix64(i));
    ASSERT_TRUE(f >= 0 && f < 1);
  }
}

TEST(Hash, MixesAndCombinesInOrder) {
  std::set<uint64_t> seen;
  for (uint64_t i = 0; i < 10000; ++i) seen.insert(mix64(i));
  EXPECT_EQ(seen.size(), 10000u);
  EXPECT_NE(hash_combine(1, 2), hash_combine(2, 1));
  EXPECT_NE(hash_combine(0, 0), 0u);
  static_assert(mix64(0) == 0);  // why hash_combine adds a constant
}

TEST(Hash, BitsAreBalanced) {
  // Avalanche: flipping one input bit flips each output bit about half the time.
  for (int bit = 0; bit < 64; bit += 7) {
    double flips = 0;
    const int n = 4000;
    for (uint64_t i = 0; i < n; ++i)
      flips += __builtin_popcountll(mix64(i * 0x9e37) ^ mix64((i * 0x9e37) ^ (uint64_t{1} << bit)));
    EXPECT_NEAR(flips / n, 32.0, 0.5) << bit;
  }
}

TEST(Permutation, IsABijection) {
  for (uint32_t n : {1u, 2u, 3u, 5u, 16u, 17u, 31u, 64u, 100u, 1000u, 4097u})
    for (uint64_t key = 0; key < 20; ++key) {
      std::vector<bool> hit(n, false);
      for (uint32_t i = 0; i < n; ++i) {
        const uint32_t p = permute_index(i, n, mix64(key));
        ASSERT_LT(p, n);
        ASSERT_FALSE(hit[p]) << "n " << n << " key " << key;
        hit[p] = true;
      }
    }
}

TEST(Permutation, KeysGiveManyDifferentPermutations) {
  std::set<std::vector<uint32_t>> perms;
  for (uint64_t key = 0; key < 1000; ++key) {
    std::vector<uint32_t> p;
    for (uint32_t i = 0; i < 16; ++i) p.push_back(permute_index(i, 16, mix64(key)));
    perms.insert(p);
  }
  EXPECT_GT(perms.size(), 900u);
}

// Chi-square over keys on where index 0 goes and on where indices (0, j) go together: pair
// structure would mean a poor permutation family.
void expect_uniform_images(uint32_t n, uint32_t j, uint32_t keys) {
  std::vector<double> first(n, 0), pair(uint64_t{n} * n, 0);
  for (uint64_t key = 0; key < keys; ++key) {
    const uint32_t a = permute_index(0, n, mix64(key)), b = permute_index(j, n, mix64(key));
    first[a] += 1;
    pair[uint64_t{a} * n + b] += 1;
  }
  std::vector<double> expected_pair(uint64_t{n} * n, 0);
  for (uint32_t a = 0; a < n; ++a)
    for (uint32_t b = 0; b < n; ++b)
      if (a != b) expected_pair[uint64_t{a} * n + b] = double(keys) / (double(n) * (n - 1));
  EXPECT_GT(test::chi2_test(first, std::vector<double>(n, double(keys) / n)).p_value, 1e-3) << n;
  EXPECT_GT(test::chi2_test(pair, expected_pair).p_value, 1e-3) << n;
}

TEST(Permutation, ImagesAreUniformOverKeys) {
  expect_uniform_images(5, 3, 40000);     // shuffle
  expect_uniform_images(12, 5, 60000);    // shuffle
  expect_uniform_images(64, 63, 200000);  // shuffle, largest
  expect_uniform_images(100, 7, 400000);  // Feistel, 3 + 4 bits, cycle-walking
}

}  // namespace
}  // namespace obscura
