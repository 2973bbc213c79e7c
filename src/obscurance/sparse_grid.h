// Sparse sampling on a grid of surface points (dissertation 8.3.1, after Christensen's occlusion
// caching): W is estimated at a subset of the points and interpolated between them. Obscurances
// vary slowly across surfaces, so most of a grid can be interpolated; where they do not (creases,
// contact, object or chart edges) a geometric error measure refines the sampling. The grid is an
// image's pixel-centre hits (render, study) or a lightmap's texels (bake).
//
// The subset is a quadtree: cells of `spacing` points, whose four corners are estimated. A cell is
// interpolated (bilinearly from its corners) when its corners all have a value, lie in one group
// (object, chart), their normals agree within normal_tolerance, their positions lie within
// distance_tolerance x dmax of each other, and their W differ by at most value_tolerance (the
// last one catches contact shadows on flat floors, which the geometry alone does not see);
// otherwise it is split in four, down to single points, which are then all estimated. A point
// inside an interpolated cell that fails the same geometric test against the cell's corners (a
// thin object in front of a wall) is estimated instead of interpolated.
//
// The error is measured, not assumed: `validation` interpolated points, drawn by a seeded hash,
// are also estimated (with the same keys as a dense pass, so the very values a dense result would
// have), and the RMSE of the interpolation against those estimates, with its standard error, is
// reported. Those points then keep their estimates.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/progress.h"
#include "core/rgb.h"
#include "core/setting_origin.h"
#include "core/vec.h"

namespace obscura {

struct SparseSettings {
  uint32_t spacing = 8;             // the coarsest cells, in grid points (a power of two)
  float normal_tolerance = 0.03f;   // 1 - cos of the largest normal angle in an interpolated cell (~14 deg)
  float distance_tolerance = 0.3f;  // largest corner distance in an interpolated cell, as a fraction of dmax
  float value_tolerance = 0.1f;     // largest difference of corner W (any channel) in an interpolated cell
  uint32_t validation = 400;        // interpolated points also estimated, to measure the error
};

// Strict: unknown keys throw InputError naming `file` and the key path under `path`.
void read_settings(const nlohmann::json& j, const std::string& path, const std::string& file, SparseSettings& s);
nlohmann::json to_json(const SparseSettings& s);
// Throws InputError for out-of-range values, naming the key of a scene file's sparse block or the
// command-line option (--sparse-spacing, ...: `origin`'s prefix and the setting's name).
void validate(const SparseSettings& s, const SettingOrigin& origin = {"", "", "--sparse-"});

// One grid point: the surface it stands for.
struct SparsePoint {
  Vec3 p, ng, ns;
  uint32_t group = 0;   // points of different groups (objects, lightmap charts) are never interpolated together
  bool valid = false;   // false: no surface here (no hit, no texel, a texel inside geometry)
};

// The geometric half of the error measure: both valid, one group, normals and positions within
// the tolerances.
bool sparse_compatible(const SparsePoint& a, const SparsePoint& b, const SparseSettings& s, float dmax);

// What the caller's estimator gives for one point.
struct SparseSample {
  Rgb w;
  uint64_t rays = 0;  // rays traced
  // The share of the point's final value that `w` stands for: 1 for a texel; for a pixel, the
  // fraction of its samples that take the cached value (the rest estimate their own). The error
  // of an interpolated point is weight x (interpolated - estimated). 0: no value here; the point
  // is then not a corner of any interpolated cell.
  float weight = 1;
};

enum SparseKind : uint8_t { kSparseNone = 0, kSparseEstimated = 1, kSparseInterpolated = 2, kSparseValidation = 3 };

struct SparseStats {
  uint64_t points = 0;        // valid grid points
  uint64_t estimated = 0;     // points estimated for the result (kind 1)
  uint64_t interpolated = 0;  // points interpolated (kind 2)
  uint32_t validation = 0;    // points estimated to measure the error (kind 3)
  uint64_t rays = 0;          // rays the estimator traced, validation included
  double rmse = 0;            // RMSE of the interpolated points' weighted error (mean over RGB)
  double rmse_stderr = 0;     // its standard error, from the validation sample
  nlohmann::json to_json() const;
};

struct SparseGridResult {
  std::vector<Rgb> w;          // per point; 0 where invalid
  std::vector<uint8_t> kind;   // SparseKind per point
  std::vector<float> weight;   // per estimated point (kinds 1, 3): the estimate's weight; else 0
  SparseStats stats;
};

// Estimates the points `indices[0 .. count)` (row-major, y * width + x) into `out`, one per index:
// a batch, so that the caller can trace all their rays as one stream (estimate_many). Called from
// several threads at once with disjoint batches; each estimate must depend only on its index.
using SparseEstimate = std::function<void(const uint32_t* indices, size_t count, SparseSample* out)>;

// `seed` chooses the validation points, `threads` 0 = all cores. Throws InputError for bad settings
// or a point count other than width * height, Cancelled on progress->cancel. The result does not
// depend on the thread count.
SparseGridResult sparse_grid(const std::vector<SparsePoint>& points, uint32_t width, uint32_t height, float dmax,
                             const SparseSettings& settings, uint64_t seed, uint32_t threads,
                             const SparseEstimate& estimate, Progress* progress);

}  // namespace obscura
