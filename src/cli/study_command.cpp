// obscura study samplers SCENE: the sampler comparison of section 4.5 (fig. 4.5-4.8), as a CSV,
// a chart, error and variance maps, and an efficiency table on stdout.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <regex>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "cli/commands.h"
#include "cli/format.h"
#include "cli/number_options.h"
#include "cli/progress_bar.h"
#include "cli/scene_setup.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "sampling/sampler.h"
#include "image/image_io.h"
#include "obscurance/ambient.h"
#include "obscurance/estimator.h"
#include "obscurance/falloff.h"
#include "render/render_job.h"
#include "render/sparse_obscurance.h"
#include "study/charts.h"
#include "study/sampler_study.h"

namespace obscura::cli {

namespace {

struct StudyOptions {
  std::string scene, out = "study", resolution = "160x120";
  std::vector<uint32_t> samples{4, 9, 16, 25, 36};
  std::vector<std::string> samplers;
  uint32_t runs = 10, reference_rays = 4096;
  std::optional<uint32_t> threads;
  std::optional<uint64_t> seed;
  std::optional<float> dmax;
  std::optional<std::string> rho, color_bleeding;
  bool progress = false;
};

struct StudySparseOptions {
  std::string scene, out = "study-sparse", resolution = "320x240";
  std::optional<std::string> sampler;  // default: the scene's render settings' (RenderSettings' default)
  uint32_t rays = 64;
  SparseSettings sparse;
  std::optional<uint32_t> threads;
  std::optional<uint64_t> seed;
  std::optional<float> dmax;
  std::optional<std::string> rho, color_bleeding;
  bool progress = false;
};

void parse_resolution(const std::string& text, uint32_t& width, uint32_t& height) {
  std::smatch m;
  static const std::regex size_re("([0-9]{1,5})x([0-9]{1,5})");
  if (!std::regex_match(text, m, size_re) || std::stoul(m[1]) == 0 || std::stoul(m[2]) == 0)
    throw InputError("", "--resolution", "'" + text + "' is not WIDTHxHEIGHT (e.g. 160x120)");
  width = std::stoul(m[1]);
  height = std::stoul(m[2]);
}

// Creates the output folder `out` (and the folders of `files` in it), then checks that each of
// `files` can be written there, so a study never fails over its output after the work.
void prepare_output_folder(const std::filesystem::path& out, std::initializer_list<const char*> files) {
  for (const char* file : files) {
    const std::filesystem::path path = out / file;
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec) throw SystemError(path.parent_path().string() + ": cannot create the output folder: " + ec.message());
    check_writable(path);
  }
}

// Sparse against dense obscurances of the same view: pixels and rays saved, time, and the error
// the sparse pass reports next to the error it actually has.
int run_sparse(const StudySparseOptions& o) {
  uint32_t width = 0, height = 0;
  parse_resolution(o.resolution, width, height);
  validate(o.sparse, SettingOrigin{});  // before the scene load; the options are --spacing, ...
  LoadedScene loaded = load_for_command(o.scene);
  ObscuranceSettings& obscurance = loaded.obscurance;
  if (o.dmax) obscurance.dmax = *o.dmax;
  if (o.rho) obscurance.rho = *o.rho;
  if (o.color_bleeding) obscurance.color_bleeding = *o.color_bleeding == "on";
  obscurance.rays = o.rays;
  validate(obscurance, SettingOrigin{});
  if (o.threads) loaded.render.threads = *o.threads;
  if (o.seed) loaded.render.seed = *o.seed;
  if (o.sampler) loaded.render.sampler = *o.sampler;
  validate(loaded.render);
  const std::string& sampler_name = loaded.render.sampler;
  const SparseSettings& settings = o.sparse;
  const std::filesystem::path out(o.out);
  prepare_output_folder(out, {"sparse.exr", "sparse.png", "dense.png"});
  const uint64_t seed = loaded.render.seed;
  const uint32_t threads = loaded.render.threads;
  EmbreeDevice device(threads);
  const RayScene scene(device, loaded.scene);
  const float dmax = obscurance.dmax ? *obscurance.dmax : default_dmax(loaded.scene);
  const auto falloff = make_falloff(obscurance.rho);
  const auto sampler = make_sampler(sampler_name, o.rays, seed);
  const ObscuranceEstimator estimator(scene, *falloff, *sampler, dmax, obscurance.color_bleeding,
                                      resolve_ambient(loaded.scene, obscurance).average_reflectivity);
  const std::vector<PrimaryHit> hits = primary_hits(scene, loaded.camera, width, height);
  Progress progress;
  cancel_on_interrupt(progress);
  SparseGridResult sparse;
  const auto t0 = std::chrono::steady_clock::now();
  {
    ProgressBar bar(progress, "sparse", o.progress);
    sparse = sparse_obscurance(hits, width, height, estimator, Dim::Obscurance, settings, seed, threads, &progress);
  }
  const auto t1 = std::chrono::steady_clock::now();
  // The dense image: every pixel estimated, with the same element keys.
  SparseSettings dense_settings = settings;
  dense_settings.spacing = 1;  // every cell a single pixel: everything estimated
  dense_settings.validation = 0;
  SparseGridResult dense;
  {
    Progress dense_progress;
    cancel_on_interrupt(dense_progress);
    ProgressBar bar(dense_progress, "dense", o.progress);
    dense = sparse_obscurance(hits, width, height, estimator, Dim::Obscurance, dense_settings, seed, threads,
                              &dense_progress);
  }
  const auto t2 = std::chrono::steady_clock::now();
  double sum = 0, worst = 0;
  uint64_t hit_pixels = 0;
  for (size_t i = 0; i < hits.size(); ++i) {
    hit_pixels += hits[i].valid;
    if (sparse.kind[i] != kSparseInterpolated) continue;
    const Rgb d = sparse.w[i] - dense.w[i];
    const double e2 = (double(d.r) * d.r + double(d.g) * d.g + double(d.b) * d.b) / 3;
    sum += e2;
    worst = std::max(worst, std::sqrt(e2));
  }
  const double actual = sparse.stats.interpolated ? std::sqrt(sum / sparse.stats.interpolated) : 0.0;
  const double ts = std::chrono::duration<double>(t1 - t0).count(), td = std::chrono::duration<double>(t2 - t1).count();
  Image img(static_cast<int>(width), static_cast<int>(height));
  img.add_layer("sparse").pixels = sparse.w;
  img.add_layer("dense").pixels = dense.w;
  ImageLayer& kind = img.add_layer("kind");
  for (size_t i = 0; i < hits.size(); ++i) kind.pixels[i] = Rgb(float(sparse.kind[i]));
  write_exr((out / "sparse.exr").string(), img);
  write_png((out / "sparse.png").string(), img, "sparse");
  write_png((out / "dense.png").string(), img, "dense");
  std::printf("%s %ux%u, %u %s rays per estimate\n", loaded.scene.source.c_str(), width, height, o.rays, sampler_name.c_str());
  std::printf("sparse: estimated %llu of %llu hit pixels (%.1f %%) + %u validation, interpolated %llu; %.3f s, %.2fM rays\n",
              static_cast<unsigned long long>(sparse.stats.estimated), static_cast<unsigned long long>(hit_pixels),
              100.0 * sparse.stats.estimated / hit_pixels, sparse.stats.validation,
              static_cast<unsigned long long>(sparse.stats.interpolated), ts, sparse.stats.rays / 1e6);
  std::printf("dense:  %.3f s, %.2fM rays (sparse took %.1f %% of the time)\n", td, dense.stats.rays / 1e6, 100 * ts / td);
  std::printf("interpolated pixels against dense: RMSE reported %.4f +- %.4f (from the validation pixels), "
              "actual %.4f, worst pixel %.4f\nwrote %s\n",
              sparse.stats.rmse, sparse.stats.rmse_stderr, actual, worst, (out / "sparse.exr").c_str());
  return 0;
}

// The 99th percentile of the hit pixels' values: a colour scale that one hot pixel cannot flatten.
float percentile99(const std::vector<float>& values, const std::vector<bool>& mask) {
  std::vector<float> v;
  for (size_t i = 0; i < values.size(); ++i)
    if (mask[i]) v.push_back(values[i]);
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(0.99 * v.size()));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

int run_study(const StudyOptions& o) {
  SamplerStudySettings study;
  parse_resolution(o.resolution, study.width, study.height);
  study.samplers = o.samplers;
  study.sample_counts = o.samples;
  study.runs = o.runs;
  study.reference_rays = o.reference_rays;
  validate(study);  // before the (slow) scene load

  LoadedScene loaded = load_for_command(o.scene);
  ObscuranceSettings& obscurance = loaded.obscurance;
  if (o.dmax) obscurance.dmax = *o.dmax;
  if (o.rho) obscurance.rho = *o.rho;
  if (o.color_bleeding) obscurance.color_bleeding = *o.color_bleeding == "on";
  study.seed = o.seed ? *o.seed : loaded.render.seed;
  study.threads = o.threads ? *o.threads : loaded.render.threads;
  validate(obscurance);
  loaded.render.threads = study.threads;
  validate(loaded.render);  // the thread count, checked as render's

  const std::filesystem::path out(o.out);
  prepare_output_folder(out, {"samplers.csv", "mse_vs_time.png", "maps/scales.csv", "maps/variance.png"});

  EmbreeDevice device(study.threads);
  const RayScene scene(device, loaded.scene);
  Progress progress;
  cancel_on_interrupt(progress);
  SamplerStudyResult r;
  {
    ProgressBar bar(progress, "study", o.progress);
    r = run_sampler_study(scene, loaded.camera, study, obscurance, out, &progress);
  }

  // CSV: one row per (sampler, count).
  const SamplerStudyCell* base = nullptr;
  std::string csv = "scene,sampler,samples,runs,width,height,mse,mse_stderr,cpu_seconds_per_image,"
                    "wall_seconds_per_image,rays_per_image,efficiency,efficiency_vs_random\n";
  for (const SamplerStudyCell& c : r.cells) {
    base = r.find("random", c.samples);
    char line[512];
    std::snprintf(line, sizeof line, "\"%s\",%s,%u,%u,%u,%u,%.6g,%.6g,%.6g,%.6g,%.0f,%.6g,%s\n",
                  loaded.scene.source.c_str(), c.sampler.c_str(), c.samples, study.runs, r.width, r.height, c.mse,
                  c.mse_stderr, c.seconds, c.wall_seconds, c.rays,
                  c.efficiency(), base ? std::to_string(c.efficiency() / base->efficiency()).c_str() : "");
    csv += line;
  }
  write_file_atomically(out / "samplers.csv", csv);

  // Maps: per sample count one colour scale for every sampler (random's 99th percentile), so the
  // maps of one count compare directly; the variance map of one ray's value (fig. 4.8).
  const std::vector<bool>& mask = r.hit;
  std::string scales = "samples,mse_map_scale_max\n";
  for (uint32_t n : study.sample_counts) {
    const SamplerStudyCell* ref = r.find("random", n);
    float vmax = percentile99(ref ? ref->mse_map : r.cells.front().mse_map, mask);
    scales += std::to_string(n) + "," + std::to_string(vmax) + "\n";
    for (const SamplerStudyCell& c : r.cells)
      if (c.samples == n)
        write_false_colour_png(out / "maps" / ("mse_" + c.sampler + "_" + std::to_string(n) + ".png"), c.mse_map, mask,
                               r.width, r.height, vmax);
  }
  const float vmax = percentile99(r.ray_variance, mask);
  write_false_colour_png(out / "maps" / "variance.png", r.ray_variance, mask, r.width, r.height, vmax);
  scales += "variance," + std::to_string(vmax) + "\n";
  write_file_atomically(out / "maps" / "scales.csv", scales);

  const std::string title = loaded.scene.source.substr(loaded.scene.source.find_last_of('/') + 1) + ", " +
                            std::to_string(r.width) + "x" + std::to_string(r.height) + ", " +
                            std::to_string(study.runs) + " runs";
  bool chart = write_mse_chart(out / "mse_vs_time", r, title);
  // Paper figures of the maps: every sampler's MSE at the middle sample count on one scale
  // (fig. 4.6), and the per-ray variance (fig. 4.8).
  const uint32_t mid = study.sample_counts[study.sample_counts.size() / 2];
  std::vector<MapPanel> panels;
  for (const SamplerStudyCell& c : r.cells)
    if (c.samples == mid) panels.push_back({c.sampler, &c.mse_map});
  const SamplerStudyCell* mid_random = r.find("random", mid);
  const float mid_vmax = percentile99(mid_random ? mid_random->mse_map : panels.front().values[0], mask);
  if (chart)
    chart = write_map_figure(out / ("mse_maps_" + std::to_string(mid)), panels, mask, r.width, r.height, mid_vmax,
                             title + ", MSE per pixel at N = " + std::to_string(mid), "MSE", 3) &&
            write_map_figure(out / "variance_map", {{"variance of one ray's W", &r.ray_variance}}, mask, r.width,
                             r.height, vmax, title, "variance", 1);

  // Table: efficiency 1 / (MSE x time) relative to random at the same count, and their geometric mean.
  std::printf("%s: %llu hit pixels of %ux%u, %u runs, reference %u stratified rays/hit%s (MSE floor %.2e)\n",
              loaded.scene.source.c_str(), static_cast<unsigned long long>(r.hit_pixels), r.width, r.height,
              study.runs, study.reference_rays, r.reference_cached ? ", cached" : "", r.reference_mse);
  std::printf("\nMSE (x 1e-4) and CPU time per image (ms, median over runs)\n%-12s", "sampler");
  for (uint32_t n : study.sample_counts) std::printf("  %17s", ("N=" + std::to_string(n)).c_str());
  std::printf("\n");
  std::vector<std::string> names = study.samplers.empty() ? sampler_names() : study.samplers;
  for (const std::string& s : names) {
    std::printf("%-12s", s.c_str());
    for (uint32_t n : study.sample_counts) {
      const SamplerStudyCell* c = r.find(s, n);
      std::printf("  %7.3f±%-4.2f %4.0f", c->mse * 1e4, c->mse_stderr * 1e4, c->seconds * 1e3);
    }
    std::printf("\n");
  }
  if (r.find("random", study.sample_counts.front())) {
    std::printf("\nefficiency 1/(MSE x time) relative to random\n%-12s", "sampler");
    for (uint32_t n : study.sample_counts) std::printf("  %6s", ("N=" + std::to_string(n)).c_str());
    std::printf("  %8s\n", "geomean");
    for (const std::string& s : names) {
      std::printf("%-12s", s.c_str());
      double log_sum = 0;
      for (uint32_t n : study.sample_counts) {
        const double rel = r.find(s, n)->efficiency() / r.find("random", n)->efficiency();
        log_sum += std::log(rel);
        std::printf("  %6.2f", rel);
      }
      std::printf("  %8.2f\n", std::exp(log_sum / study.sample_counts.size()));
    }
  }
  std::printf("\nwrote %s, %s, %s\n", (out / "samplers.csv").c_str(),
              chart ? (out / "mse_vs_time.png, mse_maps_N.png, variance_map.png").c_str() : "(no charts)",
              (out / "maps").c_str());
  if (!chart)
    std::fprintf(stderr, "obscura: warning: gnuplot not found, chart not drawn; %s is ready for it "
                         "(scripts/setup installs gnuplot-nox)\n", (out / "mse_vs_time.gp").c_str());
  return 0;
}

}  // namespace

Command add_study_command(CLI::App& app) {
  auto o = std::make_shared<StudyOptions>();
  auto so = std::make_shared<StudySparseOptions>();
  CLI::App* study = app.add_subcommand("study", "Experiments over the estimator (sections 4.5, 8.3.1)");
  study->require_subcommand(1);
  CLI::App* c = study->add_subcommand("samplers", "MSE against time of every hemisphere sampler (fig. 4.5-4.8)");
  c->add_option("scene", o->scene, "Scene: builtin:NAME, a .json scene, or a mesh file")->required();
  add_number(*c, "--samples", o->samples, "Obscurance rays per hit, comma-separated (default 4,9,16,25,36)")
      ->delimiter(',');
  c->add_option("--samplers", o->samplers, "Samplers to compare, comma-separated: " + join(sampler_names()) + " (default: all)")
      ->delimiter(',')
      ->check(CLI::IsMember(sampler_names()));
  add_number(*c, "--runs", o->runs, "Images per sampler and count, each with its own seed (default 10)");
  add_number(*c, "--reference-rays", o->reference_rays, "Stratified rays per hit of the reference (default 4096)");
  c->add_option("--resolution", o->resolution, "Image size WIDTHxHEIGHT (default 160x120)");
  add_number(*c, "--dmax", o->dmax, "Maximum obscurance distance (default: 0.4 x the scene's largest extent)");
  c->add_option("--rho", o->rho, "Falloff rho(d): " + join(falloff_names()) + " (default " + ObscuranceSettings{}.rho + ")")
      ->check(CLI::IsMember(falloff_names()));
  c->add_option("--color-bleeding", o->color_bleeding, "on (default) or off")->check(CLI::IsMember({"on", "off"}));
  add_number(*c, "--seed", o->seed, "Base seed (default 0); run k uses a seed derived from (seed, k)");
  add_number(*c, "--threads", o->threads, "Worker threads (default: all cores)");
  c->add_option("--out", o->out, "Output folder, also the reference cache (default ./study)");
  c->add_flag("--progress", o->progress, "Draw the progress bar even when stderr is not a terminal");

  CLI::App* sp = study->add_subcommand("sparse", "Sparse obscurances (8.3.1) against the dense image of one view");
  sp->add_option("scene", so->scene, "Scene: builtin:NAME, a .json scene, or a mesh file")->required();
  add_number(*sp, "--obs-rays", so->rays, "Rays per estimate (default 64)");
  sp->add_option("--sampler", so->sampler,
                 "Point set: " + join(sampler_names()) + " (default: the scene's, else " + RenderSettings{}.sampler + ")")
      ->check(CLI::IsMember(sampler_names()));
  sp->add_option("--resolution", so->resolution, "Image size WIDTHxHEIGHT (default 320x240)");
  add_number(*sp, "--spacing", so->sparse.spacing, "Coarsest cell size in pixels, a power of two (default 8)");
  add_number(*sp, "--normal-tolerance", so->sparse.normal_tolerance, "1 - cos of the normal angle a cell may span (default 0.03)");
  add_number(*sp, "--distance-tolerance", so->sparse.distance_tolerance, "Corner distance a cell may span / dmax (default 0.3)");
  add_number(*sp, "--value-tolerance", so->sparse.value_tolerance, "W difference a cell may span (default 0.1)");
  add_number(*sp, "--validation", so->sparse.validation, "Interpolated pixels also estimated to measure the error (default 400)");
  add_number(*sp, "--dmax", so->dmax, "Maximum obscurance distance");
  sp->add_option("--rho", so->rho, "Falloff rho(d): " + join(falloff_names()) + " (default " + ObscuranceSettings{}.rho + ")")
      ->check(CLI::IsMember(falloff_names()));
  sp->add_option("--color-bleeding", so->color_bleeding, "on (default) or off")->check(CLI::IsMember({"on", "off"}));
  add_number(*sp, "--seed", so->seed, "Seed (default 0)");
  add_number(*sp, "--threads", so->threads, "Worker threads (default: all cores)");
  sp->add_option("--out", so->out, "Output folder (default ./study-sparse)");
  sp->add_flag("--progress", so->progress, "Draw the progress bar even when stderr is not a terminal");
  return [o, so, sp] { return sp->parsed() ? run_sparse(*so) : run_study(*o); };
}

}  // namespace obscura::cli
