// Distribution1D: normalisation, zero weights, and a chi-square on sampled indices.
#include "sampling/distribution.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.h"
#include "sampling/chi2.h"
#include "sampling/hash.h"
#include "sampling/unit_interval.h"

namespace obscura {
namespace {

const std::vector<double> kWeights = {0, 1, 0, 3, 0.5, 0, 0, 6, 0};

TEST(Distribution1D, PmfSumsToOne) {
  const Distribution1D d(kWeights);
  EXPECT_EQ(d.size(), kWeights.size());
  EXPECT_DOUBLE_EQ(d.total(), 10.5);
  double sum = 0;
  for (size_t i = 0; i < d.size(); ++i) sum += d.pmf(i);
  EXPECT_NEAR(sum, 1.0, 1e-6);
  EXPECT_FLOAT_EQ(d.pmf(3), 3 / 10.5f);
  EXPECT_EQ(d.pmf(100), 0.0f);
}

TEST(Distribution1D, ZeroWeightsNeverSampled) {
  const Distribution1D d(kWeights);
  std::vector<float> us = {0.0f, kOneMinusEpsilon, 1.0f, -0.5f, 2.0f, std::nextafter(1 / 10.5f, 0.0f), 1 / 10.5f};
  for (int k = 0; k < 100000; ++k) us.push_back((k + 0.5f) / 100000);
  for (float u : us) {
    float pmf = -1;
    const size_t i = d.sample(u, &pmf);
    ASSERT_LT(i, d.size());
    ASSERT_GT(kWeights[i], 0) << "u " << u << " gave index " << i;
    ASSERT_EQ(pmf, d.pmf(i));
  }
  EXPECT_EQ(d.sample(0.0f, nullptr), 1u);              // first positive weight
  EXPECT_EQ(d.sample(kOneMinusEpsilon, nullptr), 7u);  // last positive weight
}

TEST(Distribution1D, ChiSquareOnSampledIndices) {
  const Distribution1D d(kWeights);
  const int n = 200000;
  std::vector<double> observed(d.size(), 0), expected(d.size(), 0);
  for (int k = 0; k < n; ++k) observed[d.sample(hash_to_float(mix64(k)), nullptr)] += 1;
  for (size_t i = 0; i < d.size(); ++i) expected[i] = n * kWeights[i] / 10.5;  // zero bins: any hit gives p = 0
  EXPECT_GT(test::chi2_test(observed, expected).p_value, 1e-3);
}

TEST(Distribution1D, SingleAndAllZero) {
  const Distribution1D one({2.5});
  float pmf = 0;
  EXPECT_EQ(one.sample(0.7f, &pmf), 0u);
  EXPECT_EQ(pmf, 1.0f);

  const Distribution1D zero({0, 0, 0});
  EXPECT_EQ(zero.total(), 0);
  pmf = -1;
  zero.sample(0.3f, &pmf);
  EXPECT_EQ(pmf, 0.0f);
  EXPECT_EQ(zero.pmf(1), 0.0f);
}

TEST(Distribution1D, RejectsBadWeights) {
  EXPECT_THROW(Distribution1D({}), InputError);
  EXPECT_THROW(Distribution1D({1, -1}), InputError);
  EXPECT_THROW(Distribution1D({1, std::numeric_limits<double>::quiet_NaN()}), InputError);
  EXPECT_THROW(Distribution1D({1, std::numeric_limits<double>::infinity()}), InputError);
}

}  // namespace
}  // namespace obscura
