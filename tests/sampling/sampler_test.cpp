// Sampler contracts: registry, range, determinism, grid structure, Halton structure.
#include "sampling/sampler.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "core/error.h"
#include "sampling/grid.h"
#include "sampling/halton_sampler.h"
#include "sampling/radical_inverse.h"
#include "sampling/unit_interval.h"

namespace obscura {
namespace {

const std::vector<std::string> kAll = {"random", "systematic", "stratified", "halton", "sobol", "r2"};

TEST(SamplerRegistry, NamesInOrder) { EXPECT_EQ(sampler_names(), kAll); }

TEST(SamplerRegistry, CreatesEachKind) {
  for (const std::string& name : sampler_names()) {
    const auto s = make_sampler(name, 16, 7);
    EXPECT_EQ(s->name(), name);
    EXPECT_EQ(s->count(), 16u);
    EXPECT_EQ(s->seed(), 7u);
  }
}

TEST(SamplerRegistry, UnknownNameIsInputError) {
  try {
    make_sampler("blue-noise", 16, 0);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "sampler: unknown sampler 'blue-noise' (choose random, systematic, stratified, halton, sobol, r2)");
    EXPECT_EQ(e.where(), "sampler");
  }
}

TEST(SamplerRegistry, ZeroCountIsInputError) {
  for (const std::string& name : kAll) EXPECT_THROW(make_sampler(name, 0, 0), InputError);
}

TEST(GridShape, AsSquareAsPossible) {
  EXPECT_EQ(grid_shape(16).n1, 4u);
  EXPECT_EQ(grid_shape(16).n2, 4u);
  EXPECT_EQ(grid_shape(8).n1, 4u);
  EXPECT_EQ(grid_shape(8).n2, 2u);
  EXPECT_EQ(grid_shape(12).n1, 4u);
  EXPECT_EQ(grid_shape(12).n2, 3u);
  EXPECT_EQ(grid_shape(5).n1, 5u);  // prime: count x 1
  EXPECT_EQ(grid_shape(5).n2, 1u);
  EXPECT_EQ(grid_shape(1).n1, 1u);
  for (uint32_t c = 1; c < 200; ++c) {
    const GridShape g = grid_shape(c);
    EXPECT_EQ(g.n1 * g.n2, c);
    EXPECT_GE(g.n1, g.n2);
  }
}

TEST(Sampler, ValuesInUnitInterval) {
  for (const std::string& name : kAll)
    for (uint32_t count : {1u, 2u, 5u, 16u, 17u, 64u}) {
      const auto s = make_sampler(name, count, 3);
      for (uint64_t e = 0; e < 100; ++e)
        for (uint32_t i = 0; i < 2 * count; ++i)  // past count too: a second round
          for (uint32_t d = 0; d < 2 * Dim::kDimsPerBounce; ++d) {
            const Vec2 u = s->get_2d(e, i, d);
            const float v = s->get_1d(e, i, d);
            ASSERT_TRUE(u.x >= 0 && u.x < 1 && u.y >= 0 && u.y < 1) << name << " " << u.x << " " << u.y;
            ASSERT_TRUE(v >= 0 && v < 1) << name << " " << v;
          }
    }
}

TEST(Sampler, UnitHelpersStayBelowOne) {
  EXPECT_LT(to_unit_float(1.0), 1.0f);
  EXPECT_LT(to_unit_float(0.99999999999), 1.0f);
  EXPECT_LT(rotate_unit(0.99999999, 0.99999999), 1.0f);
  EXPECT_EQ(rotate_unit(0.75, 0.5), 0.25f);
}

TEST(Sampler, DeterministicAndElementDependent) {
  for (const std::string& name : kAll) {
    const auto a = make_sampler(name, 16, 11), b = make_sampler(name, 16, 11), other_seed = make_sampler(name, 16, 12);
    int same_element = 0, same_seed = 0;
    for (uint64_t e = 0; e < 1000; ++e)
      for (uint32_t i = 0; i < 16; ++i) {
        const Vec2 u = a->get_2d(e, i, Dim::Obscurance), v = b->get_2d(e, i, Dim::Obscurance);
        ASSERT_EQ(u.x, v.x);
        ASSERT_EQ(u.y, v.y);
        ASSERT_EQ(a->get_1d(e, i, Dim::LobeChoice), b->get_1d(e, i, Dim::LobeChoice));
        const Vec2 w = a->get_2d(e + 1, i, Dim::Obscurance), z = other_seed->get_2d(e, i, Dim::Obscurance);
        same_element += (u.x == w.x && u.y == w.y);
        same_seed += (u.x == z.x && u.y == z.y);
      }
    EXPECT_EQ(same_element, 0) << name;
    EXPECT_EQ(same_seed, 0) << name;
  }
}

TEST(Sampler, OrderOfCallsDoesNotMatter) {
  for (const std::string& name : kAll) {
    const auto s = make_sampler(name, 8, 5);
    std::vector<float> forward, backward;
    for (uint32_t i = 0; i < 8; ++i) forward.push_back(s->get_2d(42, i, 3).x);
    for (uint32_t i = 8; i-- > 0;) backward.push_back(s->get_2d(42, i, 3).x);
    std::reverse(backward.begin(), backward.end());
    EXPECT_EQ(forward, backward) << name;
  }
}

// Cell (column, row) of every index of one element; expects exactly one point per cell.
void expect_one_point_per_cell(const Sampler& s, GridShape g, uint64_t element, uint32_t dim, uint32_t round) {
  std::set<std::pair<uint32_t, uint32_t>> cells;
  for (uint32_t i = round * s.count(); i < (round + 1) * s.count(); ++i) {
    const Vec2 u = s.get_2d(element, i, dim);
    cells.insert({static_cast<uint32_t>(u.x * g.n1), static_cast<uint32_t>(u.y * g.n2)});
  }
  EXPECT_EQ(cells.size(), s.count()) << s.name() << " element " << element;
}

// One point in each of the count strata of [0,1) for get_1d.
void expect_one_value_per_stratum(const Sampler& s, uint64_t element, uint32_t dim) {
  std::set<uint32_t> strata;
  for (uint32_t i = 0; i < s.count(); ++i) strata.insert(static_cast<uint32_t>(s.get_1d(element, i, dim) * s.count()));
  EXPECT_EQ(strata.size(), s.count()) << s.name() << " element " << element;
}

TEST(Sampler, GridSamplersPutOnePointPerCell) {
  for (const char* name : {"systematic", "stratified"})
    for (uint32_t count : {1u, 4u, 5u, 12u, 16u, 36u}) {
      const auto s = make_sampler(name, count, 9);
      for (uint64_t e = 0; e < 200; ++e)
        for (uint32_t d : {0u, 3u, 10u}) {
          expect_one_point_per_cell(*s, grid_shape(count), e, d, 0);
          expect_one_point_per_cell(*s, grid_shape(count), e, d, 1);
          expect_one_value_per_stratum(*s, e, d);
        }
    }
}

TEST(Sampler, SystematicSharesOneOffsetPerElement) {
  const auto s = make_sampler("systematic", 16, 1);
  for (uint64_t e = 0; e < 100; ++e) {
    const Vec2 first = s->get_2d(e, 0, Dim::Obscurance);
    const float fx = first.x * 4 - std::floor(first.x * 4), fy = first.y * 4 - std::floor(first.y * 4);
    for (uint32_t i = 1; i < 16; ++i) {
      const Vec2 u = s->get_2d(e, i, Dim::Obscurance);
      EXPECT_NEAR(u.x * 4 - std::floor(u.x * 4), fx, 1e-5);
      EXPECT_NEAR(u.y * 4 - std::floor(u.y * 4), fy, 1e-5);
    }
  }
}

TEST(Sampler, StratifiedJittersEachCell) {
  const auto s = make_sampler("stratified", 16, 1);
  std::set<float> offsets;
  for (uint32_t i = 0; i < 16; ++i) {
    const Vec2 u = s->get_2d(3, i, Dim::Obscurance);
    offsets.insert(u.x * 4 - std::floor(u.x * 4));
  }
  EXPECT_EQ(offsets.size(), 16u);
}

TEST(Sampler, IndexScrambleDecorrelatesDimensions) {
  // Without the per-dimension permutation, index i would fall in the same cell in every
  // dimension; with it, the two cells agree about 1 time in count.
  for (const char* name : {"systematic", "stratified"}) {
    const auto s = make_sampler(name, 16, 2);
    int same = 0, total = 0;
    for (uint64_t e = 0; e < 1000; ++e)
      for (uint32_t i = 0; i < 16; ++i, ++total) {
        const Vec2 a = s->get_2d(e, i, Dim::PixelFilter), b = s->get_2d(e, i, Dim::Obscurance);
        same += int(a.x * 4) == int(b.x * 4) && int(a.y * 4) == int(b.y * 4);
      }
    EXPECT_NEAR(double(same) / total, 1.0 / 16, 0.01) << name;
  }
}

TEST(RadicalInverse, KnownValues) {
  EXPECT_EQ(radical_inverse(2, 0), 0.0);
  EXPECT_EQ(radical_inverse(2, 1), 0.5);
  EXPECT_EQ(radical_inverse(2, 6), 0.375);  // 110 -> 0.011
  EXPECT_NEAR(radical_inverse(3, 1), 1.0 / 3, 1e-15);
  EXPECT_NEAR(radical_inverse(3, 5), 7.0 / 9, 1e-15);             // 12 -> 0.21
  EXPECT_NEAR(radical_inverse(5, 7), 2.0 / 5 + 1.0 / 25, 1e-15);  // 12 -> 0.21
  EXPECT_LT(radical_inverse(2, ~uint64_t{0}), 1.0);
  EXPECT_LT(radical_inverse(3, ~uint64_t{0}), 1.0);
}

TEST(Halton, ZeroOffsetIsTheRadicalInverse) {
  for (uint64_t i = 0; i < 1000; ++i) {
    const Vec2 p = halton_point(i, {0, 0});
    EXPECT_EQ(p.x, static_cast<float>(radical_inverse(2, i)));
    EXPECT_EQ(p.y, std::min(static_cast<float>(radical_inverse(3, i)), kOneMinusEpsilon));
  }
  const Vec2 p = halton_point(1, {0.75f, 0.5f});  // (0.5, 1/3) rotated
  EXPECT_FLOAT_EQ(p.x, 0.25f);
  EXPECT_FLOAT_EQ(p.y, 5.0f / 6);
}

// Distance on the unit torus, for comparing rotated points.
float torus_distance(float a, float b) {
  const float d = std::fabs(a - b);
  return std::min(d, 1 - d);
}

TEST(Halton, EachElementGetsTheRotatedFirstCountPoints) {
  const HaltonSampler s(12, 4);
  for (uint64_t e = 0; e < 50; ++e)
    for (uint32_t d : {0u, 3u, 9u}) {
      const Vec2 r = s.rotation(e, d);
      for (uint32_t round = 0; round < 2; ++round) {
        std::vector<bool> used(12, false);
        for (uint32_t i = round * 12; i < (round + 1) * 12; ++i) {
          const Vec2 u = s.get_2d(e, i, d);
          int match = -1;
          for (uint32_t k = 0; k < 12; ++k) {
            const Vec2 h = halton_point(round * 12 + k, r);
            if (torus_distance(u.x, h.x) < 1e-6f && torus_distance(u.y, h.y) < 1e-6f) match = int(k);
          }
          ASSERT_GE(match, 0) << "element " << e << " index " << i;
          EXPECT_FALSE(used[match]);
          used[match] = true;
        }
      }
    }
}

TEST(Halton, OneDimensionalIsStratifiedForPowersOfTwo) {
  const auto s = make_sampler("halton", 16, 8);
  for (uint64_t e = 0; e < 200; ++e) expect_one_value_per_stratum(*s, e, Dim::RussianRoulette);
}

TEST(Halton, IndexScrambleDecorrelatesDimensions) {
  const HaltonSampler s(16, 2);
  int same = 0, total = 0;
  for (uint64_t e = 0; e < 1000; ++e)
    for (uint32_t i = 0; i < 16; ++i, ++total) {
      // Same Halton point in both dimensions <=> identical un-rotated x (base 2 values k/16).
      const float a = s.get_2d(e, i, Dim::PixelFilter).x - s.rotation(e, Dim::PixelFilter).x;
      const float b = s.get_2d(e, i, Dim::Obscurance).x - s.rotation(e, Dim::Obscurance).x;
      same += torus_distance(a - std::floor(a), b - std::floor(b)) < 1e-5f;
    }
  EXPECT_NEAR(double(same) / total, 1.0 / 16, 0.01);
}

}  // namespace
}  // namespace obscura

namespace obscura {
namespace {
// The batch path must be the same function as get_2d, bit for bit, for every kind and size
// (both permutation regimes: shuffled up to 64, Feistel above).
TEST(SamplerSet, EqualsGet2dBitForBit) {
  for (const std::string& name : sampler_names())
    for (uint32_t count : {1u, 2u, 5u, 16u, 63u, 64u, 65u, 300u}) {
      const auto s = make_sampler(name, count, 1234);
      std::vector<Vec2> set(count);
      for (uint64_t element : {0ull, 7ull, 123456789ull})
        for (uint32_t dim : {0u, 3u, 11u}) {
          s->get_2d_set(element, dim, set.data());
          for (uint32_t i = 0; i < count; ++i) {
            const Vec2 p = s->get_2d(element, i, dim);
            ASSERT_EQ(p.x, set[i].x) << name << " count " << count << " i " << i;
            ASSERT_EQ(p.y, set[i].y) << name << " count " << count << " i " << i;
          }
        }
    }
}
}  // namespace
}  // namespace obscura

namespace obscura {
namespace {
// The unordered set is the same multiset of points as the ordered one.
TEST(SamplerSet, UnorderedHoldsTheSamePoints) {
  for (const std::string& name : sampler_names())
    for (uint32_t count : {1u, 2u, 5u, 16u, 100u, 256u, 1000u}) {
      const auto s = make_sampler(name, count, 99);
      std::vector<Vec2> a(count), b(count);
      s->get_2d_set(31, 3, a.data());
      s->get_2d_unordered_set(31, 3, b.data());
      auto less = [](Vec2 p, Vec2 q) { return p.x < q.x || (p.x == q.x && p.y < q.y); };
      std::sort(a.begin(), a.end(), less);
      std::sort(b.begin(), b.end(), less);
      for (uint32_t i = 0; i < count; ++i) {
        ASSERT_EQ(a[i].x, b[i].x) << name << " " << count;
        ASSERT_EQ(a[i].y, b[i].y) << name << " " << count;
      }
    }
}
}  // namespace
}  // namespace obscura

#include "sampling/r2_sampler.h"
#include "sampling/sobol_sampler.h"

namespace obscura {
namespace {

// Every elementary interval of shape 2^-a x 2^-(m-a) holds exactly one of the 2^m points.
void expect_zero_m_two_net(const std::vector<Vec2>& points, uint32_t m, const std::string& what) {
  for (uint32_t a = 0; a <= m; ++a) {
    std::set<std::pair<uint32_t, uint32_t>> boxes;
    for (const Vec2& p : points)
      boxes.insert({static_cast<uint32_t>(p.x * (1u << a)), static_cast<uint32_t>(p.y * (1u << (m - a)))});
    EXPECT_EQ(boxes.size(), points.size()) << what << " a " << a;
  }
}

TEST(Sobol, UnscrambledPointsAreKnown) {
  // The first points of Sobol' dimensions 0 and 1 in natural (not Gray-code) order: x is the
  // van der Corput sequence, y uses direction numbers 1/2, 3/4, 5/8.
  const double x[] = {0, .5, .25, .75, .125, .625, .375, .875}, y[] = {0, .5, .75, .25, .625, .125, .375, .875};
  for (uint32_t i = 0; i < 8; ++i) {
    EXPECT_EQ(sobol_dim0(i) * 0x1p-32, x[i]) << i;
    EXPECT_EQ(sobol_dim1(i) * 0x1p-32, y[i]) << i;
  }
}

TEST(Sobol, OwenScrambleIsABijectionOnEachLevel) {
  // The top `levels` digits are permuted as a tree: the 2^levels prefixes map onto themselves.
  for (uint64_t key : {1ull, 99ull, 123456789ull}) {
    std::set<uint32_t> prefixes;
    for (uint32_t p = 0; p < 64; ++p) prefixes.insert(owen_scramble(p << 26, key, 6) >> 26);
    EXPECT_EQ(prefixes.size(), 64u);
  }
  // And nested: values sharing their top d digits still share them after scrambling.
  for (uint32_t v = 0; v < 1000; ++v) {
    const uint32_t a = v * 2654435761u, b = (a & 0xff000000u) | (v * 40503u & 0x00ffffffu);
    EXPECT_EQ(owen_scramble(a, 7, 12) >> 24, owen_scramble(b, 7, 12) >> 24);
  }
}

TEST(Sobol, ScrambledSetsAreZeroMTwoNets) {
  for (uint32_t m : {2u, 4u, 6u}) {
    const SobolSampler s(1u << m, 5);
    std::vector<Vec2> set(s.count());
    for (uint64_t e = 0; e < 50; ++e)
      for (uint32_t d : {0u, 3u}) {
        s.get_2d_set(e, d, set.data());
        expect_zero_m_two_net(set, m, "element " + std::to_string(e));
        for (uint32_t round = 1; round < 3; ++round) {  // fresh scrambles are nets too
          std::vector<Vec2> next;
          for (uint32_t i = 0; i < s.count(); ++i) next.push_back(s.get_2d(e, round * s.count() + i, d));
          expect_zero_m_two_net(next, m, "round " + std::to_string(round));
        }
      }
  }
}

TEST(Sobol, OneDimensionalIsStratified) {
  for (uint32_t count : {8u, 16u}) {
    const auto s = make_sampler("sobol", count, 8);
    for (uint64_t e = 0; e < 200; ++e) expect_one_value_per_stratum(*s, e, Dim::RussianRoulette);
  }
}

TEST(R2, UnorderedSetIsTheRotatedSequence) {
  const R2Sampler s(25, 4);
  std::vector<Vec2> set(25);
  for (uint64_t e = 0; e < 50; ++e) {
    s.get_2d_unordered_set(e, Dim::Obscurance, set.data());
    const Vec2 r = s.rotation(e, Dim::Obscurance);
    for (uint32_t i = 0; i < 25; ++i) {
      const double x = std::fmod(i * kR2Alpha1 + r.x, 1.0), y = std::fmod(i * kR2Alpha2 + r.y, 1.0);
      EXPECT_LT(torus_distance(set[i].x, float(x)), 1e-6f);
      EXPECT_LT(torus_distance(set[i].y, float(y)), 1e-6f);
    }
  }
}

TEST(R2, PlasticConstant) {
  const double g = 1 / kR2Alpha1;
  EXPECT_NEAR(g * g * g, g + 1, 1e-14);
  EXPECT_NEAR(kR2Alpha2, kR2Alpha1 * kR2Alpha1, 1e-16);
}

TEST(R2, PointsAreWellSpread) {
  // Minimum toroidal distance between points of one 25-point set: R2 keeps it near its
  // lattice-like spacing (0.141 = 0.71 / sqrt(N) for N = 25, whatever the rotation); 25
  // independent uniform points come within about 0.03 of each other.
  const auto s = make_sampler("r2", 25, 3);
  std::vector<Vec2> set(25);
  for (uint64_t e = 0; e < 20; ++e) {
    s->get_2d_set(e, 0, set.data());
    float closest = 1;
    for (uint32_t i = 0; i < 25; ++i)
      for (uint32_t j = i + 1; j < 25; ++j) {
        const float dx = torus_distance(set[i].x, set[j].x), dy = torus_distance(set[i].y, set[j].y);
        closest = std::min(closest, std::sqrt(dx * dx + dy * dy));
      }
    EXPECT_GT(closest, 0.08f) << e;
  }
}

}  // namespace
}  // namespace obscura
