// Ray-throughput probe: the limit for obscurance rays on a scene, measured with Embree alone, next
// to obscura's estimator tracing the very same rays. It validates as it times: the hits Embree
// reports directly must give the same W as the estimator, or the probe fails.
//
//   obscura_ray_probe SCENE [--width 800 --height 600 --rays 5 --dmax D --threads T --repeat R]
//                           [--bake vertex|atlas [--resolution N]]
//
// With --bake the points are the bake's elements instead of the camera's first hits (vertices, or
// the texels of an atlas of N x N), and one more row times the whole bake job (run_bake: chunks,
// the value store, the validity probe of atlas texels) on the same elements.
//
// Methods are timed in interleaved rounds (best of --repeat each), so drifting load on a shared
// machine hits them alike. Prints one markdown table row per method: rays, seconds, Mrays/s, ratio
// to the best Embree method, and the W difference (0 up to float summation order; estimate_many
// must equal estimate up to the few float ULPs by which Embree's stream and single-ray triangle
// tests can differ).
#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "bake/bake_elements.h"
#include "bake/bake_job.h"
#include "bake/baker.h"
#include "core/frame.h"
#include "obscurance/estimator.h"
#include "render/pinhole_camera.h"
#include "render/render_job.h"
#include "sampling/hash.h"
#include "sampling/sampler.h"
#include "sampling/warp.h"
#include "scene/auto_camera.h"
#include "scene/scene_loader.h"

using namespace obscura;
using Clock = std::chrono::steady_clock;

namespace {

struct Options {
  std::string scene;
  uint32_t width = 800, height = 600, rays = 5, threads = 0, repeat = 3;
  float dmax = 0;
  std::string bake;  // empty: render hit points; vertex | atlas: the bake's elements
  int resolution = 512;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] {
      if (i + 1 >= argc) std::exit((std::fprintf(stderr, "missing value for %s\n", a.c_str()), 2));
      return std::string(argv[++i]);
    };
    if (a == "--width") o.width = std::stoul(next());
    else if (a == "--height") o.height = std::stoul(next());
    else if (a == "--rays") o.rays = std::stoul(next());
    else if (a == "--dmax") o.dmax = std::stof(next());
    else if (a == "--threads") o.threads = std::stoul(next());
    else if (a == "--repeat") o.repeat = std::stoul(next());
    else if (a == "--bake") o.bake = next();
    else if (a == "--resolution") o.resolution = std::stoi(next());
    else if (o.scene.empty()) o.scene = a;
    else std::exit((std::fprintf(stderr, "unknown argument %s\n", a.c_str()), 2));
  }
  if (o.scene.empty()) std::exit((std::fprintf(stderr, "usage: obscura_ray_probe SCENE [options]\n"), 2));
  return o;
}

// A separate, minimal Embree scene built straight from the meshes: the probe must not share
// obscura's ray code, or it would measure obscura against itself.
RTCScene build_plain_scene(RTCDevice device, const Scene& scene) {
  RTCScene s = rtcNewScene(device);
  // The same build settings as obscura's RayScene, so only the query code differs.
  rtcSetSceneFlags(s, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(s, RTC_BUILD_QUALITY_MEDIUM);
  for (uint32_t id = 0; id < scene.objects.size(); ++id) {
    const TriangleMesh& m = scene.objects[id].mesh;
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, m.positions.size() + 1));
    std::memcpy(v, m.positions.data(), m.positions.size() * 12);
    auto* idx = static_cast<uint32_t*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, m.triangle_count()));
    std::memcpy(idx, m.indices.data(), m.indices.size() * 4);
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(s, g, id);
    rtcReleaseGeometry(g);
  }
  rtcCommitScene(s);
  return s;
}

struct HitPoint {
  Vec3 p, ng, ns;
  uint64_t element;
};

// Times methods in interleaved rounds (A B C ... A B C ...) and keeps each one's best: on a shared,
// noisy machine, load that drifts during the run then falls on every method alike, so the ratios
// between rows are fair. `reset` runs untimed before each timed call (restoring ray arrays).
class InterleavedTimer {
 public:
  size_t add(std::function<void()> reset, std::function<void()> run) {
    methods_.push_back({std::move(reset), std::move(run), 1e30});
    return methods_.size() - 1;
  }
  void run(uint32_t rounds) {
    for (uint32_t r = 0; r < rounds; ++r)
      for (Method& m : methods_) {
        m.reset();
        const auto t0 = Clock::now();
        m.run();
        m.best = std::min(m.best, std::chrono::duration<double>(Clock::now() - t0).count());
      }
  }
  double best(size_t i) const { return methods_[i].best; }

 private:
  struct Method {
    std::function<void()> reset, run;
    double best;
  };
  std::vector<Method> methods_;
};

}  // namespace

int run(int argc, char** argv) {
  const Options o = parse(argc, argv);
  const Scene scene = load_scene(o.scene);
  EmbreeDevice device(o.threads);
  const RayScene rs(device, scene);
  // dmax as `obscura render` would use it: the option, else the scene file's, else the default.
  ObscuranceSettings scene_settings;
  if (scene.settings.contains("obscurance"))
    read_settings(scene.settings["obscurance"], "/obscurance", scene.source, scene_settings);
  const float dmax = o.dmax > 0 ? o.dmax : scene_settings.dmax ? *scene_settings.dmax : default_dmax(rs.bounds());
  const Camera camera = scene.camera ? *scene.camera : frame_bounds(scene.bounds());
  const PinholeCamera pinhole(camera, o.width, o.height);
  tbb::task_arena arena(o.threads > 0 ? int(o.threads) : tbb::task_arena::automatic);

  // The same hit points the renderer's first bounce sees (pixel centres), or the bake's elements.
  std::vector<HitPoint> points;
  BakeSettings bake;
  BakeElements elements;
  if (!o.bake.empty()) {
    bake.target = parse_bake_target(o.bake, "--bake");
    bake.rays = o.rays;
    bake.atlas.resolution = o.resolution;
    bake.invalid_probe_rays = 0;  // the probe times obscurance rays only
    Warnings warnings;
    elements = make_bake_elements(scene, bake, warnings);
    for (size_t i = 0; i < elements.elements.size(); ++i) {
      const BakeElement& e = elements.elements[i];
      if (e.usable) points.push_back({e.origin, e.geometric_normal, e.normal, i});
    }
  } else {
    for (uint32_t y = 0; y < o.height; ++y)
      for (uint32_t x = 0; x < o.width; ++x) {
        const Ray ray = pinhole.generate(x + 0.5f, y + 0.5f);
        Hit hit;
        if (!rs.intersect(ray, &hit)) continue;
        const SurfacePoint sp = rs.surface(ray, hit);
        points.push_back({sp.position, sp.geometric_normal, sp.shading_normal, uint64_t(y) * o.width + x});
      }
  }
  const auto sampler = make_sampler("halton", o.rays, 1);
  const auto falloff = make_falloff("sqrt");

  // The exact rays the estimator casts, precomputed so Embree's time is all that is timed.
  std::vector<RTCRayHit> rays;
  rays.reserve(points.size() * o.rays);
  for (const HitPoint& hp : points) {
    const Frame frame(hp.ns);
    for (uint32_t i = 0; i < o.rays; ++i) {
      const Vec3 dir = frame.to_world(cosine_hemisphere(sampler->get_2d(hp.element, i, Dim::Obscurance)));
      if (dot(dir, hp.ng) <= 0) continue;
      const Ray r = spawn_ray(hp.p, hp.ng, dir, dmax);
      RTCRayHit rh{};
      rh.ray.org_x = r.origin.x, rh.ray.org_y = r.origin.y, rh.ray.org_z = r.origin.z;
      rh.ray.dir_x = r.direction.x, rh.ray.dir_y = r.direction.y, rh.ray.dir_z = r.direction.z;
      rh.ray.tnear = 0, rh.ray.tfar = dmax, rh.ray.mask = ~0u;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rays.push_back(rh);
    }
  }
  RTCScene plain = build_plain_scene(device.handle(), scene);
  std::vector<RTCRayHit> work(rays.size());
  std::vector<RTCRay> occlusion(rays.size());

  const size_t n = rays.size();
  auto reset_work = [&] { work = rays; };
  auto reset_occlusion = [&] {
    for (size_t i = 0; i < n; ++i) occlusion[i] = rays[i].ray;
  };
  InterleavedTimer timer;
  auto single_rays = [&] {
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& r) {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        for (size_t i = r.begin(); i != r.end(); ++i) rtcIntersect1(plain, &ctx, &work[i]);
      });
    });
  };
  const size_t i_single = timer.add(reset_work, single_rays);
  const size_t i_stream = timer.add(reset_work, [&] {
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& r) {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        rtcIntersect1M(plain, &ctx, &work[r.begin()], unsigned(r.size()), sizeof(RTCRayHit));
      });
    });
  });
  const size_t i_occluded = timer.add(reset_occlusion, [&] {
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& r) {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        for (size_t i = r.begin(); i != r.end(); ++i) rtcOccluded1(plain, &ctx, &occlusion[i]);
      });
    });
  });

  // obscura's estimator on the same points and rays, W summed for validation.
  const ObscuranceEstimator est(rs, *falloff, *sampler, dmax, false, Rgb(1.0f));
  std::vector<float> w_estimator(points.size());
  uint64_t estimator_rays = 0;
  const size_t i_estimator = timer.add([] {}, [&] {
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) {
          const HitPoint& hp = points[i];
          w_estimator[i] = est.estimate(hp.p, hp.ng, hp.ns, hp.element, Dim::Obscurance).w.r;
        }
      });
    });
  });
  // The same estimates, many points per call: their rays traced as Embree streams.
  std::vector<float> w_many(points.size());
  const size_t i_many = timer.add([] {}, [&] {
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
        ObscuranceScratch scratch;
        std::vector<ObscuranceQuery> queries;
        std::vector<ObscuranceEstimate> estimates(r.size());
        for (size_t i = r.begin(); i != r.end(); ++i)
          queries.push_back({points[i].p, points[i].ng, points[i].ns, points[i].element});
        est.estimate_many(queries.data(), queries.size(), Dim::Obscurance, estimates.data(), scratch);
        for (size_t i = r.begin(); i != r.end(); ++i) w_many[i] = estimates[i - r.begin()].w.r;
      });
    });
  });
  // The whole bake job on the same elements (no colour bleeding, sqrt rho, halton: the same rays).
  size_t i_bake = 0;
  uint64_t bake_rays = 0;
  std::unique_ptr<Baker> baker;
  if (!o.bake.empty()) {
    ObscuranceSettings obscurance;
    obscurance.dmax = dmax;
    obscurance.color_bleeding = false;
    RenderSettings render;
    render.sampler = "halton";
    render.seed = 1;
    render.threads = o.threads;
    baker = std::make_unique<Baker>(rs, elements, bake, obscurance, render);
    i_bake = timer.add([] {}, [&] {
      BakeJobOptions job;
      job.threads = o.threads;
      BakeValues values;
      bake_rays = run_bake(*baker, values, job, nullptr).rays;
    });
  }
  timer.run(o.repeat);
  const double t_single = timer.best(i_single), t_stream = timer.best(i_stream), t_occluded = timer.best(i_occluded);
  const double t_estimator = timer.best(i_estimator), t_many = timer.best(i_many);
  const double t_bake = o.bake.empty() ? 0 : timer.best(i_bake);
  // The single-ray hits, for validation (the stream and occlusion rounds overwrote `work`).
  reset_work();
  single_rays();
  const std::vector<RTCRayHit>& single_hits = work;
  for (const HitPoint& hp : points) {
    const Frame frame(hp.ns);
    for (uint32_t i = 0; i < o.rays; ++i)
      estimator_rays += dot(frame.to_world(cosine_hemisphere(sampler->get_2d(hp.element, i, Dim::Obscurance))), hp.ng) > 0;
  }
  // Validation: W rebuilt from the probe's own single-ray hits must equal the estimator's.
  double w_probe_sum = 0, w_estimator_sum = 0;
  size_t k = 0;
  for (size_t p = 0; p < points.size(); ++p) {
    const Frame frame(points[p].ns);
    double w = 0;
    for (uint32_t i = 0; i < o.rays; ++i) {
      const Vec3 dir = frame.to_world(cosine_hemisphere(sampler->get_2d(points[p].element, i, Dim::Obscurance)));
      if (dot(dir, points[p].ng) <= 0) continue;
      const RTCRayHit& h = single_hits[k++];
      w += h.hit.geomID == RTC_INVALID_GEOMETRY_ID ? 1.0 : (*falloff)(h.ray.tfar, dmax);
    }
    w_probe_sum += w / o.rays;
    w_estimator_sum += w_estimator[p];
  }
  const double w_error = std::fabs(w_probe_sum - w_estimator_sum) / std::max<size_t>(1, points.size());
  // estimate_many must equal estimate up to Embree's stream arithmetic (float ULPs in a hit's t).
  double w_many_error = 0;
  for (size_t p = 0; p < points.size(); ++p) w_many_error = std::max(w_many_error, double(std::fabs(w_many[p] - w_estimator[p])));
  // Rays that meet mirrors or glass are followed by the estimator (obscurance/nondiffuse.h), so W
  // rebuilt from the first hits alone can only be checked where every material is diffuse.
  bool diffuse_only = true;
  for (const SceneObject& object : scene.objects)
    diffuse_only = diffuse_only && scene.materials[object.material].is_purely_diffuse();
  const bool valid = estimator_rays == n && (!diffuse_only || w_error < 1e-5) && w_many_error < 1e-6;

  const double best = std::max({n / t_single, n / t_stream});
  std::printf("| scene | triangles | method | rays | seconds | Mrays/s | vs best Embree | W mean abs diff |\n");
  std::printf("|---|---:|---|---:|---:|---:|---:|---:|\n");
  auto row = [&](const char* method, uint64_t count, double t, double diff) {
    std::printf("| %s | %zu | %s | %llu | %.3f | %.2f | %.0f%% | %s |\n", o.scene.c_str(), scene.triangle_count(), method,
                static_cast<unsigned long long>(count), t, count / t / 1e6, 100.0 * (count / t) / best,
                diff < 0 ? "" : std::to_string(diff).c_str());
  };
  row("Embree rtcIntersect1 (closest, dmax)", n, t_single, -1);
  row("Embree rtcIntersect1M stream (closest, dmax)", n, t_stream, -1);
  row("Embree rtcOccluded1 (any hit, dmax)", n, t_occluded, -1);
  row("obscura estimate, one point per call (sqrt rho, halton)", estimator_rays, t_estimator, w_error);
  row("obscura estimate_many, as render and bake use it", estimator_rays, t_many, w_many_error);
  if (!o.bake.empty()) row("obscura bake job (run_bake)", bake_rays, t_bake, -1);
  std::printf("\n%s %zu, %u rays each, dmax %.4g, threads %s; validation %s%s\n",
              o.bake.empty() ? "hit points" : ("bake elements (" + o.bake + ")").c_str(), points.size(), o.rays, dmax,
              o.threads ? std::to_string(o.threads).c_str() : "all", valid ? "passed" : "FAILED",
              diffuse_only ? "" : " (non-diffuse materials: W against Embree's first hits not checked, estimate_many against estimate is)");
  rtcReleaseScene(plain);
  return valid ? 0 : 1;
}

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "obscura_ray_probe: error: %s\n", e.what());
    return 1;
  }
}
