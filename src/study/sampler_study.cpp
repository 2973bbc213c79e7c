#include "study/sampler_study.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <sys/resource.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numeric>

#include "core/error.h"
#include "core/json_values.h"
#include "image/image_io.h"
#include "obscurance/estimator.h"
#include "render/primary_hits.h"
#include "render/render_job.h"
#include "sampling/hash.h"
#include "sampling/sampler.h"

namespace obscura {

namespace {

// Bumped whenever the reference's meaning changes, so stale caches are never reused.
constexpr int kReferenceVersion = 1;

struct ImagePass {
  std::vector<Rgb> w;
  std::vector<float> ray_variance;
  uint64_t rays = 0;
  double seconds = 0;      // wall time
  double cpu_seconds = 0;  // CPU time of the whole process (user + system) over the pass
};

double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// W at every hit pixel with one sampler, on the study's arena; element = pixel index.
ImagePass obscurance_pass(const std::vector<PrimaryHit>& hits, const ObscuranceEstimator& estimator,
                          tbb::task_arena& arena, uint32_t width, uint32_t height, Progress* progress,
                          bool keep_variance) {
  ImagePass pass;
  pass.w.assign(hits.size(), Rgb(0.0f));
  if (keep_variance) pass.ray_variance.assign(hits.size(), 0.0f);
  std::atomic<uint64_t> rays{0};
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = process_cpu_seconds();
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<uint32_t>(0, height, 1), [&](const tbb::blocked_range<uint32_t>& r) {
      uint64_t row_rays = 0;
      for (uint32_t y = r.begin(); y != r.end(); ++y) {
        if (progress && progress->cancel.load(std::memory_order_relaxed)) return;
        for (uint32_t x = 0; x < width; ++x) {
          const size_t i = size_t{y} * width + x;
          if (!hits[i].valid) continue;
          const ObscuranceEstimate e = estimator.estimate(hits[i].p, hits[i].ng, hits[i].ns, i, Dim::Obscurance);
          pass.w[i] = e.w;
          if (keep_variance) pass.ray_variance[i] = (e.variance.r + e.variance.g + e.variance.b) / 3;
          row_rays += e.traced;
        }
        if (progress) {
          progress->done += uint64_t{width} * estimator.rays_per_estimate();
          progress->rays += row_rays;
        }
        rays += row_rays;
        row_rays = 0;
      }
    });
  });
  if (progress && progress->cancel) throw Cancelled();
  pass.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  pass.cpu_seconds = process_cpu_seconds() - cpu_start;
  pass.rays = rays;
  return pass;
}

double squared_error(Rgb a, Rgb b) {
  const double dr = a.r - b.r, dg = a.g - b.g, db = a.b - b.b;
  return (dr * dr + dg * dg + db * db) / 3;
}

// Everything the reference depends on, as canonical JSON: its hash names the cache file.
nlohmann::json reference_key(const RayScene& scene, const Camera& camera, const SamplerStudySettings& study,
                             const ObscuranceSettings& obscurance, float dmax, Rgb rave) {
  const Scene& s = scene.scene();
  nlohmann::json materials = nlohmann::json::array();
  for (const Material& m : s.materials)
    materials.push_back({m.name, to_json_array(m.color), m.diffuse, m.color_texture ? 1 : 0});
  const Bounds3 b = scene.bounds();
  return {{"version", kReferenceVersion},
          {"scene", s.source},
          {"triangles", s.triangle_count()},
          {"bounds", {to_json_array(b.lo), to_json_array(b.hi)}},
          {"materials", materials},
          {"camera", {to_json_array(camera.position), to_json_array(camera.look_at), to_json_array(camera.up),
                      camera.fov_degrees}},
          {"width", study.width},
          {"height", study.height},
          {"reference_rays", study.reference_rays},
          {"seed", study.seed},
          {"dmax", dmax},
          {"rho", obscurance.rho},
          {"color_bleeding", obscurance.color_bleeding},
          {"Rave", to_json_array(rave)}};
}

std::string hex64(uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

uint64_t hash_string(const std::string& text) {
  uint64_t h = 0x6a09e667f3bcc908ull;
  for (unsigned char c : text) h = hash_combine(h, c);
  return hash_combine(h, text.size());
}

}  // namespace

const SamplerStudyCell* SamplerStudyResult::find(const std::string& sampler, uint32_t samples) const {
  for (const SamplerStudyCell& c : cells)
    if (c.sampler == sampler && c.samples == samples) return &c;
  return nullptr;
}

void validate(const SamplerStudySettings& s) {
  for (const std::string& name : s.samplers) make_sampler(name, 1, 0);  // throws with the list of names
  if (s.sample_counts.empty()) throw InputError("", "--samples", "give at least one sample count");
  for (uint32_t n : s.sample_counts)
    if (n == 0 || n > kMaxObscuranceRays)
      throw InputError("", "--samples", "sample counts must be between 1 and " + std::to_string(kMaxObscuranceRays));
  if (s.runs < 2) throw InputError("", "--runs", "at least 2 runs are needed for an error estimate");
  if (s.width == 0 || s.height == 0 || s.width > 16384 || s.height > 16384)
    throw InputError("", "--resolution", "width and height must be between 1 and 16384");
  if (s.reference_rays < 64 || s.reference_rays > kMaxObscuranceRays)
    throw InputError("", "--reference-rays",
                     "the reference needs between 64 and " + std::to_string(kMaxObscuranceRays) + " rays");
}

SamplerStudyResult run_sampler_study(const RayScene& scene, const Camera& camera, const SamplerStudySettings& in,
                                     const ObscuranceSettings& obscurance, const std::filesystem::path& cache_dir,
                                     Progress* progress) {
  SamplerStudySettings study = in;
  if (study.samplers.empty()) study.samplers = sampler_names();
  validate(study);
  validate(obscurance);
  const float dmax = obscurance.dmax ? *obscurance.dmax : default_dmax(scene.scene());
  const Rgb rave = resolve_ambient(scene.scene(), obscurance).average_reflectivity;
  const auto falloff = make_falloff(obscurance.rho);
  tbb::task_arena arena(study.threads > 0 ? static_cast<int>(study.threads) : tbb::task_arena::automatic);

  SamplerStudyResult result;
  result.width = study.width;
  result.height = study.height;
  const std::vector<PrimaryHit> hits = primary_hits(scene, camera, study.width, study.height);
  for (const PrimaryHit& h : hits) result.hit_pixels += h.valid, result.hit.push_back(h.valid);
  if (result.hit_pixels == 0) throw InputError(scene.scene().source, "", "the camera sees no geometry");

  uint64_t total = uint64_t{study.width} * study.height * study.reference_rays;
  for (uint32_t n : study.sample_counts) total += uint64_t{study.width} * study.height * n * study.runs * study.samplers.size();
  if (progress) progress->total = total;

  // The reference: cached by the hash of everything it depends on, the key kept beside it.
  const nlohmann::json key = reference_key(scene, camera, study, obscurance, dmax, rave);
  const std::string name = "reference-" + hex64(hash_string(key.dump()));
  result.reference_path = cache_dir / (name + ".exr");
  const std::filesystem::path key_path = cache_dir / (name + ".json");
  std::error_code ec;
  std::filesystem::create_directories(cache_dir, ec);
  if (ec) throw SystemError(cache_dir.string() + ": cannot create directory: " + ec.message());
  bool cached = false;
  if (std::filesystem::exists(result.reference_path) && std::filesystem::exists(key_path)) {
    std::ifstream f(key_path);
    nlohmann::json stored = nlohmann::json::parse(f, nullptr, false);
    if (!stored.is_discarded() && stored == key) {
      const Image img = read_exr(result.reference_path.string());
      const ImageLayer* w = img.find("obscurance");
      const ImageLayer* v = img.find("variance");
      if (w && v && img.width == int(study.width) && img.height == int(study.height)) {
        result.reference = w->pixels;
        result.ray_variance.resize(v->pixels.size());
        for (size_t i = 0; i < v->pixels.size(); ++i) result.ray_variance[i] = v->pixels[i].r;
        cached = true;
      }
    }
  }
  if (cached) {
    if (progress) progress->done += uint64_t{study.width} * study.height * study.reference_rays;
  } else {
    const auto sampler = make_sampler("stratified", study.reference_rays, hash_combine(study.seed, 0x7265666572656e63ull));
    const ObscuranceEstimator estimator(scene, *falloff, *sampler, dmax, obscurance.color_bleeding, rave);
    ImagePass pass = obscurance_pass(hits, estimator, arena, study.width, study.height, progress, true);
    result.reference = std::move(pass.w);
    result.ray_variance = std::move(pass.ray_variance);
    result.reference_seconds = pass.seconds;
    Image img(static_cast<int>(study.width), static_cast<int>(study.height));
    img.add_layer("obscurance").pixels = result.reference;
    ImageLayer& v = img.add_layer("variance");
    for (size_t i = 0; i < v.pixels.size(); ++i) v.pixels[i] = Rgb(result.ray_variance[i]);
    write_exr(result.reference_path.string(), img);
    std::ofstream(key_path) << key.dump(2) << "\n";
  }
  result.reference_cached = cached;
  // The reference's own MSE, estimated from its per-ray variance; stratification only lowers it,
  // so this is an upper bound on the floor it adds to every cell's MSE.
  double floor = 0;
  for (size_t i = 0; i < hits.size(); ++i)
    if (hits[i].valid) floor += result.ray_variance[i] / study.reference_rays;
  result.reference_mse = floor / result.hit_pixels;

  // Runs outermost, so every sampler sees the same stretch of machine load: on a shared machine
  // the load changes over minutes, and running one sampler's runs back to back would hand it
  // whatever load that stretch had.
  const size_t cells = study.samplers.size() * study.sample_counts.size();
  std::vector<std::vector<double>> mse_runs(cells), cpu_runs(cells), wall_runs(cells);
  result.cells.resize(cells);
  for (uint32_t run = 0; run < study.runs; ++run)
    for (size_t k = 0; k < cells; ++k) {
      SamplerStudyCell& cell = result.cells[k];
      cell.sampler = study.samplers[k / study.sample_counts.size()];
      cell.samples = study.sample_counts[k % study.sample_counts.size()];
      if (run == 0) cell.mse_map.assign(hits.size(), 0.0f);
      const auto sampler = make_sampler(cell.sampler, cell.samples, hash_combine(study.seed, run));
      const ObscuranceEstimator estimator(scene, *falloff, *sampler, dmax, obscurance.color_bleeding, rave);
      const ImagePass pass = obscurance_pass(hits, estimator, arena, study.width, study.height, progress, false);
      double sum = 0;
      for (size_t i = 0; i < hits.size(); ++i) {
        if (!hits[i].valid) continue;
        const double e2 = squared_error(pass.w[i], result.reference[i]);
        sum += e2;
        cell.mse_map[i] += static_cast<float>(e2 / study.runs);
      }
      mse_runs[k].push_back(sum / result.hit_pixels);
      cpu_runs[k].push_back(pass.cpu_seconds);
      wall_runs[k].push_back(pass.seconds);
      cell.rays += double(pass.rays) / study.runs;
    }
  for (size_t k = 0; k < cells; ++k) {
    SamplerStudyCell& cell = result.cells[k];
    const std::vector<double>& m = mse_runs[k];
    const double mean = std::accumulate(m.begin(), m.end(), 0.0) / study.runs;
    double var = 0;
    for (double v : m) var += (v - mean) * (v - mean);
    cell.mse = mean;
    cell.mse_stderr = std::sqrt(var / (study.runs - 1) / study.runs);
    cell.seconds = median(cpu_runs[k]);
    cell.wall_seconds = median(wall_runs[k]);
  }
  return result;
}

}  // namespace obscura
