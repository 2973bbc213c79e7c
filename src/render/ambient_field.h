// The ambient intensity IA measured from light paths, for the whole scene (`--ambient lightshot`)
// and per region and orientation (`--ambient local`, dissertation 8.3.2).
//
// Obscurances give a diffuse point P the indirect light R(P) IA W(P). The light that really
// arrives there after one or more bounces is E_ind(P) / pi (radiance units). Over a set of
// surfaces both agree when
//     IA = integral of E_ind / pi dA  /  integral of W dA,
// and each integral has an estimator that converges to a property of the surfaces, not of their
// triangles: the numerator from the arrivals of light-shot paths after their first bounce (each
// carries its power; their sum over K paths estimates the integral), the denominator from points
// sampled uniformly by area, stratified, with W estimated at each by the same estimator the
// render uses (falloff, dmax, colour bleeding, non-diffuse policy). With colour bleeding W holds
// R(Q) and its IA grows to match: both modes give the same light.
//
// The surfaces are binned by a grid of cubic cells over the scene's bounds (`cells` along its
// largest extent) and by six orientations (the normal's +-x, +-y, +-z, weighted by the squared
// normal component, so the weights of a unit normal sum to 1). Each bin's area is exact (the
// triangles clipped by the cell planes); its W is the mean of the area samples in it. Reached
// bins are those whose region (cells twice as large) receives at least 2 % of the scene's mean
// indirect light per area; the light-shot IA sums over
// them, so surfaces the light does not reach (the outside of a room's walls, the inside of a
// closed cupboard) do not dilute it, and the area reached is their area. The local IA
// at a point is the ratio of the two sums interpolated trilinearly between cell centres and by
// the point's orientation weights (numerator and denominator interpolated apart, so empty cells
// never pull it to zero), falling back to the light-shot IA where no sample lies near.
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <vector>

#include "accel/ray_scene.h"
#include "core/bounds.h"
#include "obscurance/estimator.h"
#include "render/light_shooting.h"

namespace obscura {

struct AmbientFieldSettings {
  uint32_t cells = 16;             // along the scene's largest extent
  uint32_t min_bounce = 2;         // arrivals counted: 2 = all indirect light; 3 beside VPLs
  // Area samples per cell-sized patch of surface, and obscurance rays of each one's W: they only
  // estimate a bin's mean W (its area is exact); 8 x 8 measured as good as 32 x 16 on the Cornell
  // box's indirect light against path tracing (bench/RESULTS.md).
  uint32_t samples_per_cell = 8;
  uint32_t rays_per_sample = 8;
};

// One of the six orientation bins' weights of a unit normal: squared components on their sides.
std::array<float, 6> orientation_weights(Vec3 n);

class AmbientField {
 public:
  // Sets up the grid over `bounds`; then add_arrivals (every batch of a shot), add_area_samples,
  // finish.
  AmbientField(const Bounds3& bounds, const AmbientFieldSettings& settings);

  // Arrivals of `paths` light paths (a PhotonSink's batches, in path order).
  void add_arrivals(const PhotonArrival* arrivals, size_t count);
  // Points sampled by area over every surface side light can land on, W estimated at each.
  void add_area_samples(const RayScene& scene, const ObscuranceEstimator& estimator, uint64_t seed);
  // Relative standard errors of the light so far: of its total over every bin (the light-shot
  // IA's numerator), and the median over reached bins, weighted by their light, of a bin's sum
  // (its arrivals taken as independent): the local IA's noise before interpolation smooths it.
  struct LightError {
    double global = 0, local = 0;
  };
  LightError light_error() const;
  // Divides by the shot's path count; computes the light-shot IA, its error and the area reached.
  void finish(uint32_t paths);

  // IA at `p` for a surface whose (obscurance-side) normal is `n`.
  Rgb at(Vec3 p, Vec3 n) const;

  Rgb global() const { return global_; }                // the light-shot IA over every reached bin
  Rgb global_error() const { return global_error_; }    // its standard error
  // Surface sides light can land on (two-sided materials count twice), and those it reached.
  double total_area() const { return total_area_; }
  // The area of the bins reached (exact: triangles clipped by the cells), and its standard error
  // from the chance that a region's light falls on the other side of the threshold.
  double area_reached() const { return area_reached_; }
  double area_reached_error() const { return area_reached_error_; }
  double local_error() const { return local_error_; }  // light_error().local at finish()
  uint64_t area_samples() const { return samples_; }
  uint64_t arrivals() const { return arrivals_; }
  const AmbientFieldSettings& settings() const { return settings_; }
  std::array<uint32_t, 3> dimensions() const { return {nx_, ny_, nz_}; }
  float cell_size() const { return cell_; }
  // The local IA's range over the area samples (mean of channels; 5th and 95th percentiles too).
  struct Range {
    Rgb min, max;
    float p05 = 0, p95 = 0;
  };
  Range range() const { return range_; }

  // Grid, counts, global IA and error, area reached and the local range.
  nlohmann::json to_json() const;

 private:
  struct Bin {
    double power[3] = {0, 0, 0};  // sum of arrival power (x orientation weight)
    double power2 = 0;            // sum of squares of the arrivals' channel-mean power (x weight)
    double area = 0;              // exact surface area in the cell (x orientation weight)
    double w_sum[3] = {0, 0, 0};  // sum of the area samples' W (x orientation weight)
    double w2_sum[3] = {0, 0, 0}; // and of their squares
    double hits = 0;              // arrivals (x orientation weight)
    double weight_sum = 0, weight2_sum = 0;  // sums of their orientation weights and squares
    double area_w[3] = {0, 0, 0}; // area x mean W: the denominator
  };
  // Adds every triangle's area to the bins of the cells it crosses (clipped by the cell planes).
  void add_exact_areas(const Scene& scene);
  size_t cell_index(Vec3 p) const;
  Rgb ratio_at(Vec3 p, Vec3 n, bool* found) const;

  AmbientFieldSettings settings_;
  Bounds3 bounds_;
  float cell_ = 1;
  uint32_t nx_ = 1, ny_ = 1, nz_ = 1;
  std::vector<std::array<Bin, 6>> bins_;
  // What at() reads, built by finish(): per cell and bin the light (r, g, b) then the denominator
  // (r, g, b), as floats side by side (a lookup touches 8 cells: 1 KB instead of 8 KB of bins).
  std::vector<float> table_;
  // Per path sums of the counted arrivals, for the standard error of the numerator.
  uint32_t current_path_ = UINT32_MAX, paths_seen_ = 0;
  double path_sum_[3] = {0, 0, 0}, sum_[3] = {0, 0, 0}, sum2_[3] = {0, 0, 0};
  uint64_t arrivals_ = 0;
  // The area samples, kept for the range once the arrivals are in.
  struct Sample {
    Vec3 p, n;
  };
  std::vector<Sample> samples_list_;
  uint64_t samples_ = 0;
  double total_area_ = 0;
  Rgb global_, global_error_;
  double area_reached_ = 0, area_reached_error_ = 0, local_error_ = 0;
  Rgb w_variance_;  // of one area sample's W about its bin's mean, pooled over bins
  Range range_;
};

}  // namespace obscura
