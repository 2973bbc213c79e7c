#include "render/ambient_field.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "core/json_values.h"
#include "sampling/hash.h"
#include "sampling/sampler.h"

namespace obscura {

namespace {
constexpr uint64_t kMinSamples = 4096, kMaxSamples = 1u << 20;
constexpr size_t kSampleBlock = 1024;  // area samples per parallel task, in sample order
constexpr size_t kRangeSamples = 65536;
constexpr uint32_t kReachedCoarsening = 2;  // "reached" is judged on cells this many times larger
constexpr double kReachedFraction = 0.02;  // of the mean indirect light per area

float channel_mean(Rgb c) { return (c.r + c.g + c.b) / 3.0f; }
}  // namespace

std::array<float, 6> orientation_weights(Vec3 n) {
  const float x2 = n.x * n.x, y2 = n.y * n.y, z2 = n.z * n.z, sum = x2 + y2 + z2;
  const float k = sum > 0 ? 1.0f / sum : 0.0f;
  return {n.x > 0 ? x2 * k : 0.0f, n.x < 0 ? x2 * k : 0.0f, n.y > 0 ? y2 * k : 0.0f,
          n.y < 0 ? y2 * k : 0.0f, n.z > 0 ? z2 * k : 0.0f, n.z < 0 ? z2 * k : 0.0f};
}

AmbientField::AmbientField(const Bounds3& bounds, const AmbientFieldSettings& settings) : settings_(settings) {
  settings_.cells = std::max(settings_.cells, 1u);
  bounds_ = bounds.empty() ? Bounds3{Vec3(0, 0, 0), Vec3(1, 1, 1)} : bounds;
  const Vec3 extent = bounds_.diagonal();
  const float largest = max_component(extent);
  cell_ = largest > 0 && std::isfinite(largest) ? largest / float(settings_.cells) : 1.0f;
  auto count = [&](float e) {
    return std::clamp(uint32_t(std::ceil(e / cell_ - 1e-4f)), 1u, settings_.cells);
  };
  nx_ = count(extent.x), ny_ = count(extent.y), nz_ = count(extent.z);
  bins_.assign(size_t(nx_) * ny_ * nz_, {});
}

size_t AmbientField::cell_index(Vec3 p) const {
  auto axis = [&](float v, float lo, uint32_t n) {
    const float g = (v - lo) / cell_;
    return g >= 0 ? std::min(uint32_t(g), n - 1) : 0u;  // NaN and below the bounds: the first cell
  };
  return (size_t(axis(p.z, bounds_.lo.z, nz_)) * ny_ + axis(p.y, bounds_.lo.y, ny_)) * nx_ +
         axis(p.x, bounds_.lo.x, nx_);
}

void AmbientField::add_arrivals(const PhotonArrival* arrivals, size_t count) {
  for (size_t i = 0; i < count; ++i) {
    const PhotonArrival& a = arrivals[i];
    if (a.path != current_path_) {  // arrivals come in path order: close the previous path's sum
      for (int c = 0; c < 3; ++c) sum_[c] += path_sum_[c], sum2_[c] += path_sum_[c] * path_sum_[c], path_sum_[c] = 0;
      current_path_ = a.path;
      paths_seen_ = a.path + 1;
    }
    if (a.bounce < settings_.min_bounce || !a.power.is_finite()) continue;
    ++arrivals_;
    const std::array<float, 6> o = orientation_weights(a.normal);
    std::array<Bin, 6>& cell = bins_[cell_index(a.position)];
    const double mean_power = channel_mean(a.power);
    for (int b = 0; b < 6; ++b)
      if (o[b] > 0) {
        for (int c = 0; c < 3; ++c) cell[b].power[c] += double(a.power[c]) * o[b];
        cell[b].power2 += mean_power * mean_power * o[b] * o[b];
        cell[b].hits += o[b];
      }
    for (int c = 0; c < 3; ++c) path_sum_[c] += a.power[c];
  }
}

namespace {

// A convex polygon of a triangle cut by cell planes (at most 3 + 2 x 3 corners).
struct Polygon {
  Vec3 v[12];
  int n = 0;
};

// The part of `in` with coordinate `axis` below `plane` (`below`) and the rest (`above`).
void split(const Polygon& in, int axis, float plane, Polygon& below, Polygon& above) {
  below.n = above.n = 0;
  for (int i = 0; i < in.n; ++i) {
    const Vec3 a = in.v[i], b = in.v[(i + 1) % in.n];
    const float da = a[axis] - plane, db = b[axis] - plane;
    if (da <= 0) below.v[below.n++] = a;
    if (da >= 0) above.v[above.n++] = a;
    if ((da < 0 && db > 0) || (da > 0 && db < 0)) {
      const Vec3 x = a + (b - a) * (da / (da - db));
      below.v[below.n++] = x;
      above.v[above.n++] = x;
    }
  }
}

double polygon_area(const Polygon& p) {
  Vec3 sum(0, 0, 0);
  for (int i = 1; i + 1 < p.n; ++i) sum += cross(p.v[i] - p.v[0], p.v[i + 1] - p.v[0]);
  return 0.5 * double(length(sum));
}

}  // namespace

void AmbientField::add_exact_areas(const Scene& s) {
  const uint32_t counts[3] = {nx_, ny_, nz_};
  for (const SceneObject& object : s.objects) {
    const bool two_sided = s.materials[object.material].two_sided;
    const TriangleMesh& mesh = object.mesh;
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
      Polygon tri;
      tri.n = 3;
      for (int k = 0; k < 3; ++k) tri.v[k] = mesh.positions[mesh.indices[3 * t + k]];
      const Vec3 winding = cross(tri.v[1] - tri.v[0], tri.v[2] - tri.v[0]);
      const double full = 0.5 * double(length(winding));
      if (!(full > 0) || !std::isfinite(full)) continue;
      const std::array<float, 6> front = orientation_weights(winding), back = orientation_weights(-winding);
      // Cut along x, then each piece along y, then along z; every final piece lies in one cell.
      auto cut = [&](auto&& self, const Polygon& poly, int axis, uint32_t cell[3]) -> void {
        if (axis == 3) {
          const double area = polygon_area(poly);
          std::array<Bin, 6>& bins = bins_[(size_t(cell[2]) * ny_ + cell[1]) * nx_ + cell[0]];
          for (int b = 0; b < 6; ++b) bins[b].area += area * (front[b] + (two_sided ? back[b] : 0.0f));
          return;
        }
        const float lo = bounds_.lo[axis];
        float mn = INFINITY, mx = -INFINITY;
        for (int i = 0; i < poly.n; ++i) mn = std::min(mn, poly.v[i][axis]), mx = std::max(mx, poly.v[i][axis]);
        auto index = [&](float v) {
          const float g = (v - lo) / cell_;
          return g >= 0 ? std::min(uint32_t(g), counts[axis] - 1) : 0u;
        };
        const uint32_t first = index(mn), last = index(mx);
        Polygon rest = poly, below, above;
        for (uint32_t i = first; i < last; ++i) {
          split(rest, axis, lo + float(i + 1) * cell_, below, above);
          if (below.n >= 3) {
            cell[axis] = i;
            self(self, below, axis + 1, cell);
          }
          rest = above;
          if (rest.n < 3) return;
        }
        cell[axis] = last;
        self(self, rest, axis + 1, cell);
      };
      uint32_t cell[3] = {0, 0, 0};
      cut(cut, tri, 0, cell);
    }
  }
}

void AmbientField::add_area_samples(const RayScene& scene, const ObscuranceEstimator& estimator, uint64_t seed) {
  const Scene& s = scene.scene();
  // Every triangle with a finite positive area, by cumulative area (double: millions of them).
  struct Triangle {
    uint32_t object, triangle;
  };
  std::vector<Triangle> triangles;
  std::vector<double> cumulative;
  double total = 0;
  for (uint32_t o = 0; o < s.objects.size(); ++o) {
    const TriangleMesh& mesh = s.objects[o].mesh;
    for (uint32_t t = 0; t < mesh.triangle_count(); ++t) {
      const double a = mesh.triangle_area(t);
      if (!(a > 0) || !std::isfinite(a)) continue;
      total += a;
      triangles.push_back({o, t});
      cumulative.push_back(total);
    }
  }
  if (triangles.empty()) return;
  add_exact_areas(s);
  const double wanted = settings_.samples_per_cell * total / (double(cell_) * cell_);
  const uint64_t m = std::clamp(uint64_t(std::ceil(std::min(wanted, 1e12))), kMinSamples, kMaxSamples);

  // Sample j: stratified in cumulative area, a uniform point of its triangle; a query per side
  // that light can land on (the front; the back too for two-sided materials).
  std::vector<ObscuranceQuery> queries;
  queries.reserve(m * 2);
  for (uint64_t j = 0; j < m; ++j) {
    const uint64_t key = hash_combine(seed, j);
    const double u = (double(j) + hash_to_float(hash_combine(key, 0))) / double(m) * total;
    const size_t index = std::min<size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin(),
                                          triangles.size() - 1);
    const Triangle& tri = triangles[index];
    const float su = std::sqrt(hash_to_float(hash_combine(key, 1))), v = hash_to_float(hash_combine(key, 2));
    Hit hit;
    hit.object = tri.object;
    hit.triangle = tri.triangle;
    hit.b1 = su * (1 - v);
    hit.b2 = su * v;
    const TriangleMesh& mesh = s.objects[tri.object].mesh;
    const uint32_t* idx = &mesh.indices[3 * size_t(tri.triangle)];
    const Vec3 winding = normalize(cross(mesh.positions[idx[1]] - mesh.positions[idx[0]],
                                         mesh.positions[idx[2]] - mesh.positions[idx[0]]));
    const bool two_sided = s.materials[s.objects[tri.object].material].two_sided;
    for (int side = 0; side < (two_sided ? 2 : 1); ++side) {
      const Vec3 facing = side == 0 ? winding : -winding;
      const SurfacePoint sp = scene.surface(Ray{Vec3(0, 0, 0), -facing}, hit);
      queries.push_back({sp.position, sp.geometric_normal, sp.shading_normal, hash_combine(key, 3 + side)});
    }
  }
  std::vector<ObscuranceEstimate> w(queries.size());
  const size_t blocks = (queries.size() + kSampleBlock - 1) / kSampleBlock;
  tbb::parallel_for(size_t(0), blocks, [&](size_t b) {
    thread_local ObscuranceScratch scratch;
    const size_t first = b * kSampleBlock, count = std::min(kSampleBlock, queries.size() - first);
    estimator.estimate_many(&queries[first], count, Dim::Obscurance, &w[first], scratch);
  });
  // W per bin: the mean over its samples, times its exact area; a bin too small to hold a
  // sample takes the mean W of every sample.
  samples_list_.reserve(queries.size());
  double mean_w[3] = {0, 0, 0};
  for (size_t i = 0; i < queries.size(); ++i) {
    const Rgb value = w[i].w.is_finite() ? w[i].w : Rgb(0.0f);
    samples_list_.push_back({queries[i].p, queries[i].ng});
    const std::array<float, 6> o = orientation_weights(queries[i].ng);
    std::array<Bin, 6>& cell = bins_[cell_index(queries[i].p)];
    for (int b = 0; b < 6; ++b)
      if (o[b] > 0) {
        for (int c = 0; c < 3; ++c) {
          cell[b].w_sum[c] += double(value[c]) * o[b];
          cell[b].w2_sum[c] += double(value[c]) * value[c] * o[b];
        }
        cell[b].weight_sum += o[b];
        cell[b].weight2_sum += double(o[b]) * o[b];
      }
    for (int c = 0; c < 3; ++c) mean_w[c] += double(value[c]) / double(queries.size());
  }
  total_area_ = 0;
  double scatter[3] = {0, 0, 0}, weights = 0;
  for (std::array<Bin, 6>& cell : bins_)
    for (Bin& b : cell) {
      total_area_ += b.area;
      if (b.weight_sum > 0) {
        weights += b.weight_sum;
        for (int c = 0; c < 3; ++c) scatter[c] += std::max(0.0, b.w2_sum[c] - b.w_sum[c] * b.w_sum[c] / b.weight_sum);
      }
      for (int c = 0; c < 3; ++c) b.area_w[c] = b.area * (b.weight_sum > 0 ? b.w_sum[c] / b.weight_sum : mean_w[c]);
    }
  for (int c = 0; c < 3; ++c) w_variance_[c] = weights > 0 ? float(scatter[c] / weights) : 0.0f;
  samples_ = m;
}

void AmbientField::finish(uint32_t paths) {
  for (int c = 0; c < 3; ++c) sum_[c] += path_sum_[c], sum2_[c] += path_sum_[c] * path_sum_[c], path_sum_[c] = 0;
  local_error_ = light_error().local;
  const double k = std::max(paths, 1u);
  table_.assign(bins_.size() * 36, 0.0f);
  for (size_t i = 0; i < bins_.size(); ++i)
    for (int b = 0; b < 6; ++b) {
      Bin& bin = bins_[i][b];
      for (int c = 0; c < 3; ++c) {
        bin.power[c] /= k;
        table_[i * 36 + b * 6 + c] = float(bin.power[c]);
        table_[i * 36 + b * 6 + 3 + c] = float(bin.area_w[c]);
      }
    }

  // Reached: the bin's region receives indirect light per unit area of at least kReachedFraction
  // of the scene's mean, judged on cells twice as large. A bare "some arrival fell in" is
  // unstable: light leaking through a crack would make the outside of a room's walls reached in
  // one shot and not in the next, and bins would keep joining as paths grow; on the local cells
  // themselves the threshold still moved the cathedral's IA 7 % between 30k and 400k paths, on
  // cells twice as large 1-2 % (at four times, 3 %, but then a block's inside shares a cell with
  // its lit outside and dilutes the term). The error of the area reached: the chance that each region's light, given its
  // own relative error, falls on the other side of the threshold (normal approximation).
  const uint32_t f = settings_.cells >= 2 ? kReachedCoarsening : 1;
  const uint32_t cx = (nx_ + f - 1) / f, cy = (ny_ + f - 1) / f, cz = (nz_ + f - 1) / f;
  auto coarse = [&](size_t i) {
    const size_t x = i % nx_, y = (i / nx_) % ny_, z = i / (size_t(nx_) * ny_);
    return ((z / f) * cy + y / f) * cx + x / f;
  };
  struct Region {
    double power = 0, power2 = 0, area = 0;
  };
  std::vector<std::array<Region, 6>> regions(size_t(cx) * cy * cz);
  double all_power = 0, all_area = 0;
  for (size_t i = 0; i < bins_.size(); ++i)
    for (int b = 0; b < 6; ++b) {
      Region& r = regions[coarse(i)][b];
      const double power = (bins_[i][b].power[0] + bins_[i][b].power[1] + bins_[i][b].power[2]) / 3;
      r.power += power, r.power2 += bins_[i][b].power2 / (k * k), r.area += bins_[i][b].area;
      all_power += power, all_area += bins_[i][b].area;
    }
  const double threshold = all_area > 0 ? kReachedFraction * all_power / all_area : 0;
  std::vector<std::array<uint8_t, 6>> reached(regions.size());
  double d[3] = {0, 0, 0}, d_var[3] = {0, 0, 0}, reached_var = 0;
  area_reached_ = 0;
  for (size_t i = 0; i < regions.size(); ++i)
    for (int b = 0; b < 6; ++b) {
      const Region& r = regions[i][b];
      if (!(r.area > 0)) continue;
      const double density = r.power / r.area;
      reached[i][b] = r.power > 0 && density >= threshold;
      if (reached[i][b]) area_reached_ += r.area;
      if (r.power > 0) {
        const double z = std::abs(density / threshold - 1) / (std::sqrt(r.power2) / r.power);
        const double flip = 0.5 * std::erfc(z / std::sqrt(2.0));
        reached_var += r.area * r.area * flip * (1 - flip);
      }
    }
  // The denominator over reached bins. Its error: each bin's mean W has the variance of one
  // sample about its bin's mean (pooled over bins) over its samples' effective count; bins add
  // as independent.
  for (size_t i = 0; i < bins_.size(); ++i)
    for (int bin = 0; bin < 6; ++bin) {
      const Bin& b = bins_[i][bin];
      if (!reached[coarse(i)][bin]) continue;
      for (int c = 0; c < 3; ++c) {
        d[c] += b.area_w[c];
        // The weighted mean's variance: sum o^2 / (sum o)^2 of one sample's.
        if (b.weight_sum > 0) d_var[c] += b.area * b.area * w_variance_[c] * b.weight2_sum / (b.weight_sum * b.weight_sum);
      }
    }
  area_reached_error_ = std::sqrt(reached_var);
  for (int c = 0; c < 3; ++c) {
    const double numerator = sum_[c] / k;
    const double numerator_var = std::max(0.0, sum2_[c] / k - numerator * numerator) / k;
    if (d[c] > 0 && numerator > 0) {
      global_[c] = float(numerator / d[c]);
      const double rel2 = numerator_var / (numerator * numerator) + d_var[c] / (d[c] * d[c]);
      global_error_[c] = float(global_[c] * std::sqrt(rel2));
    } else {
      global_[c] = 0, global_error_[c] = 0;
    }
  }

  // The local IA's range, over (at most kRangeSamples) area samples spread through the list.
  std::vector<float> means;
  const size_t step = std::max<size_t>(1, samples_list_.size() / kRangeSamples);
  range_.min = Rgb(INFINITY), range_.max = Rgb(0.0f);
  for (size_t i = 0; i < samples_list_.size(); i += step) {
    const Rgb ia = at(samples_list_[i].p, samples_list_[i].n);
    for (int c = 0; c < 3; ++c) range_.min[c] = std::min(range_.min[c], ia[c]), range_.max[c] = std::max(range_.max[c], ia[c]);
    means.push_back(channel_mean(ia));
  }
  if (means.empty()) {
    range_ = Range{};
  } else {
    std::sort(means.begin(), means.end());
    range_.p05 = means[size_t(0.05 * double(means.size() - 1))];
    range_.p95 = means[size_t(0.95 * double(means.size() - 1))];
  }
  samples_list_.clear();
  samples_list_.shrink_to_fit();
  bins_.clear();  // at() reads table_ from now on
  bins_.shrink_to_fit();
}

AmbientField::LightError AmbientField::light_error() const {
  LightError out;
  // The sums so far, with the open path's; the worst channel.
  const double k = paths_seen_;
  for (int c = 0; c < 3; ++c) {
    const double sum = sum_[c] + path_sum_[c], sum2 = sum2_[c] + path_sum_[c] * path_sum_[c];
    if (sum > 0 && k > 1) {
      const double mean = sum / k;
      out.global = std::max(out.global, std::sqrt(std::max(0.0, sum2 / k - mean * mean) / k) / mean);
    }
  }
  // Median over reached bins, weighted by their light, of sqrt(sum w^2) / sum w.
  std::vector<std::pair<double, double>> bins;
  double weight_sum = 0;
  for (const std::array<Bin, 6>& cell : bins_)
    for (const Bin& b : cell) {
      const double power = (b.power[0] + b.power[1] + b.power[2]) / 3;
      if (power > 0) {
        bins.push_back({std::sqrt(b.power2) / power, power});
        weight_sum += power;
      }
    }
  std::sort(bins.begin(), bins.end());
  double below = 0;
  for (const auto& [error, weight] : bins)
    if ((below += weight) >= 0.5 * weight_sum) {
      out.local = error;
      break;
    }
  return out;
}

Rgb AmbientField::ratio_at(Vec3 p, Vec3 n, bool* found) const {
  const std::array<float, 6> o = orientation_weights(n);
  const float gx = (p.x - bounds_.lo.x) / cell_ - 0.5f, gy = (p.y - bounds_.lo.y) / cell_ - 0.5f,
              gz = (p.z - bounds_.lo.z) / cell_ - 0.5f;
  if (!(std::isfinite(gx) && std::isfinite(gy) && std::isfinite(gz))) {
    *found = false;
    return Rgb(0.0f);
  }
  const float fx = std::floor(gx), fy = std::floor(gy), fz = std::floor(gz);
  const float tx = gx - fx, ty = gy - fy, tz = gz - fz;
  auto clamp_axis = [](float i, uint32_t n) { return uint32_t(std::clamp(i, 0.0f, float(n - 1))); };
  float num[3] = {0, 0, 0}, den[3] = {0, 0, 0};
  for (int corner = 0; corner < 8; ++corner) {
    const int dx = corner & 1, dy = (corner >> 1) & 1, dz = corner >> 2;
    const float t = (dx ? tx : 1 - tx) * (dy ? ty : 1 - ty) * (dz ? tz : 1 - tz);
    if (t <= 0) continue;
    const size_t index = (size_t(clamp_axis(fz + dz, nz_)) * ny_ + clamp_axis(fy + dy, ny_)) * nx_ + clamp_axis(fx + dx, nx_);
    const float* cell = &table_[index * 36];
    for (int b = 0; b < 6; ++b) {
      if (o[b] <= 0) continue;
      const float weight = t * o[b];
      const float* bin = cell + b * 6;
      for (int c = 0; c < 3; ++c) num[c] += weight * bin[c], den[c] += weight * bin[3 + c];
    }
  }
  *found = den[0] > 0 || den[1] > 0 || den[2] > 0;
  Rgb out;
  for (int c = 0; c < 3; ++c) out[c] = den[c] > 0 ? num[c] / den[c] : global_[c];
  return out;
}

Rgb AmbientField::at(Vec3 p, Vec3 n) const {
  bool found = false;
  const Rgb ia = ratio_at(p, n, &found);
  return found ? ia : global_;
}

nlohmann::json AmbientField::to_json() const {
  return {{"cells", {nx_, ny_, nz_}},
          {"cell_size", cell_},
          {"min_bounce", settings_.min_bounce},
          {"arrivals", arrivals_},
          {"area_samples", samples_},
          {"rays_per_area_sample", settings_.rays_per_sample},
          {"IA", to_json_array(global_)},
          {"IA_standard_error", to_json_array(global_error_)},
          {"local_relative_error", local_error_},
          {"area_reached", area_reached_},
          {"area_reached_standard_error", area_reached_error_},
          {"total_area", total_area_},
          {"local_IA", {{"min", to_json_array(range_.min)}, {"max", to_json_array(range_.max)},
                        {"p05", range_.p05}, {"p95", range_.p95}}}};
}

}  // namespace obscura
