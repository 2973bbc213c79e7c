// The quadtree of obscurance/sparse_grid.h on synthetic grids: groups (objects, charts) are never
// interpolated together, a point of another group inside a smooth cell is estimated, and bad
// settings name their option.
#include "obscurance/sparse_grid.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace obscura {
namespace {

// A flat 17 x 17 grid with constant W: only the group test can stop interpolation.
SparseGridResult flat_grid(uint32_t split_at, bool stray) {
  const uint32_t n = 17;
  std::vector<SparsePoint> points(n * n);
  for (uint32_t y = 0; y < n; ++y)
    for (uint32_t x = 0; x < n; ++x)
      points[y * n + x] = {Vec3{0.01f * x, 0, 0.01f * y}, Vec3{0, 1, 0}, Vec3{0, 1, 0}, x >= split_at ? 1u : 0u, true};
  if (stray) points[10 * n + 11].group = 7;
  SparseSettings s;
  s.validation = 0;
  const SparseEstimate constant = [](const uint32_t*, size_t count, SparseSample* out) {
    for (size_t k = 0; k < count; ++k) out[k] = {Rgb(0.5f), 1, 1.0f};
  };
  return sparse_grid(points, n, n, 1.0f, s, 0, 1, constant, nullptr);
}

TEST(SparseGrid, GroupsAreNeverInterpolatedTogether) {
  const uint32_t n = 17;
  const SparseGridResult one = flat_grid(n, false);  // every point in group 0
  EXPECT_EQ(one.stats.estimated, 9u) << "one group, flat, constant W: only the coarse corners are estimated";
  const SparseGridResult two = flat_grid(5, false);
  for (uint32_t y = 0; y < n; ++y) {
    // Any cell holding columns 4 and 5 spans both groups, so neither is ever interpolated.
    EXPECT_EQ(two.kind[y * n + 4], kSparseEstimated) << "row " << y;
    EXPECT_EQ(two.kind[y * n + 5], kSparseEstimated) << "row " << y;
  }
  EXPECT_GT(two.stats.interpolated, 0u);
  // A point of another group inside an interpolated cell is estimated, not interpolated.
  const SparseGridResult stray = flat_grid(n, true);
  EXPECT_EQ(stray.kind[10 * n + 11], kSparseEstimated);
  EXPECT_EQ(stray.stats.estimated, 10u);
}

TEST(SparseGrid, BadSettingsNameTheOption) {
  SparseSettings s;
  s.spacing = 6;
  try {
    validate(s);
    FAIL() << "spacing 6 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--sparse-spacing"), std::string::npos) << e.what();
  }
  s.spacing = 8;
  s.normal_tolerance = -1;
  EXPECT_THROW(validate(s), InputError);
}

}  // namespace
}  // namespace obscura
