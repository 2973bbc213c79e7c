// AO-ray throughput probe: Embree alone on exactly the ambient-occlusion rays that `obscura render
// --integrator ao` traces (its camera samples, its AO rays per hit, in its order), by every way
// Embree offers to trace them, next to obscura's own renders of the same image. It validates as it
// times: the AO image rebuilt from Embree's rtcOccluded1 answers must equal obscura's, and every
// other method's answers are compared with rtcOccluded1's.
//
//   obscura_ao_probe SCENE [--width 400 --height 300 --spp 64 --ao-rays 16 --distance 0.5]
//                          [--sampler halton --seed 0 --threads T --repeat R --tile-stride K]
//
// The rays are built tile by tile (16 x 16 pixels, as render_job), in the renderer's order (pixel
// by pixel, sample by sample, the AO rays of a sample together), and cut into the renderer's
// batches (128 camera samples: the rays of one AO integrator call). Every method is timed on a
// batch's rays in turn before the next batch: the rays stay in the cache, as the renderer's do
// between generating and tracing them, and the methods see the same machine load. --tile-stride K
// probes every K-th tile only. Times (wall clock, and the threads' CPU time, which preemption on a
// loaded machine does not inflate) are summed over the batches per thread and divided by the
// threads; obscura's renders (the whole image) run between the probe's passes, --repeat rounds,
// best of each.
#include <embree3/rtcore.h>
#include <sys/resource.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <functional>
#include <numeric>
#include <string>
#include <vector>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "core/frame.h"
#include "render/integrator.h"
#include "render/light_set.h"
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

constexpr uint32_t kTileSize = 16;       // render_job's tiles
constexpr size_t kBatchSamples = 128;    // render_job's camera samples per trace_many call

struct Options {
  std::string scene;
  uint32_t width = 400, height = 300, spp = 64, ao_rays = 16, threads = 0, repeat = 3, tile_stride = 1;
  bool renders = true;  // --no-render: the probe's methods only
  float distance = 0.5f;
  std::string sampler = "halton";
  uint64_t seed = 0;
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
    else if (a == "--spp") o.spp = std::stoul(next());
    else if (a == "--ao-rays") o.ao_rays = std::stoul(next());
    else if (a == "--distance") o.distance = std::stof(next());
    else if (a == "--sampler") o.sampler = next();
    else if (a == "--seed") o.seed = std::stoull(next());
    else if (a == "--threads") o.threads = std::stoul(next());
    else if (a == "--repeat") o.repeat = std::stoul(next());
    else if (a == "--tile-stride") o.tile_stride = std::max(1ul, std::stoul(next()));
    else if (a == "--no-render") o.renders = false;
    else if (o.scene.empty()) o.scene = a;
    else std::exit((std::fprintf(stderr, "unknown argument %s\n", a.c_str()), 2));
  }
  if (o.scene.empty()) std::exit((std::fprintf(stderr, "usage: obscura_ao_probe SCENE [options]\n"), 2));
  return o;
}

double thread_cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

double process_cpu_seconds() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

RTCRay to_rtc(const Ray& r) {
  RTCRay x{};
  x.org_x = r.origin.x, x.org_y = r.origin.y, x.org_z = r.origin.z;
  x.dir_x = r.direction.x, x.dir_y = r.direction.y, x.dir_z = r.direction.z;
  x.tnear = 0, x.tfar = r.tmax, x.mask = ~0u;
  return x;
}

// K consecutive rays (from `first`, fewer at the end) as one SOA packet with its valid mask.
template <int K, typename Packet>
void to_packet(const RTCRay* rays, size_t first, size_t n, Packet& p, int* valid) {
  RTCRayN* q = reinterpret_cast<RTCRayN*>(&p);
  for (int i = 0; i < K; ++i) {
    const bool v = first + i < n;
    const RTCRay& r = rays[v ? first + i : first];
    valid[i] = v ? -1 : 0;
    RTCRayN_org_x(q, K, i) = r.org_x, RTCRayN_org_y(q, K, i) = r.org_y, RTCRayN_org_z(q, K, i) = r.org_z;
    RTCRayN_dir_x(q, K, i) = r.dir_x, RTCRayN_dir_y(q, K, i) = r.dir_y, RTCRayN_dir_z(q, K, i) = r.dir_z;
    RTCRayN_tnear(q, K, i) = r.tnear, RTCRayN_tfar(q, K, i) = r.tfar, RTCRayN_time(q, K, i) = 0;
    RTCRayN_mask(q, K, i) = ~0u, RTCRayN_id(q, K, i) = 0, RTCRayN_flags(q, K, i) = 0;
  }
}

template <int K, typename Packet>
bool packet_occluded(const Packet& p, int i) {
  return RTCRayN_tfar(reinterpret_cast<RTCRayN*>(const_cast<Packet*>(&p)), K, i) < 0.0f;
}

// 64-byte aligned storage, for the valid masks of packets (rtcOccluded16 needs them aligned).
template <typename T>
struct AlignedAllocator {
  using value_type = T;
  AlignedAllocator() = default;
  template <typename U>
  AlignedAllocator(const AlignedAllocator<U>&) {}
  T* allocate(size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(64))); }
  void deallocate(T* p, size_t) { ::operator delete(p, std::align_val_t(64)); }
  bool operator==(const AlignedAllocator&) const { return true; }
};

uint32_t spread_bits(uint32_t x) {  // 10 bits -> every third of 30
  x &= 0x3ff;
  x = (x | (x << 16)) & 0x030000ff;
  x = (x | (x << 8)) & 0x0300f00f;
  x = (x | (x << 4)) & 0x030c30c3;
  x = (x | (x << 2)) & 0x09249249;
  return x;
}

// One tile's rays, in the renderer's order, with what validation needs.
struct TileRays {
  std::vector<RTCRayHit> camera;       // one per camera sample
  std::vector<RTCRay> ao;              // the AO rays, a sample's together
  std::vector<uint32_t> ao_sample;     // per AO ray: its camera sample (tile-local)
  std::vector<uint32_t> batch_first;   // first AO ray of each render batch, plus the end
  std::vector<uint32_t> sample_pixel;  // per camera sample: its image pixel
  std::vector<CameraSample> samples;   // the camera samples, as render_job hands them out
};

// Per ray, what Embree answered: 1 if occluded (AO rays), or 1 + the triangle hit (camera rays).
using Answers = std::vector<uint32_t>;

struct Method {
  std::string name;
  bool camera = false;  // times the camera rays instead of the AO rays
  // Untimed set-up, then the timed trace, which leaves Embree's answers in `answers`.
  std::function<void(const TileRays&, Answers& answers)> prepare, run;
  bool answers = true;  // false: leaves none (obscura's pieces that only push or render)
  bool embree = true;   // Embree alone (false: obscura's own code, not a candidate for the best)
};

}  // namespace

int run(int argc, char** argv) {
  const Options o = parse(argc, argv);
  const Scene scene = load_scene(o.scene);
  EmbreeDevice device(o.threads);
  const RayScene rs(device, scene);
  const Camera camera = scene.camera ? *scene.camera : frame_bounds(scene.bounds());
  const PinholeCamera pinhole(camera, o.width, o.height);
  tbb::task_arena arena(o.threads > 0 ? int(o.threads) : tbb::task_arena::automatic);
  const int threads = arena.max_concurrency();
  // Embree alone, on the very BVH obscura traces (one BVH in the cache for every method).
  RTCScene plain = rs.embree_scene();

  RenderSettings render;
  render.integrator = "ao";
  render.width = o.width, render.height = o.height, render.spp = o.spp;
  render.sampler = o.sampler, render.seed = o.seed, render.threads = o.threads;
  render.ao_distance = o.distance;
  ObscuranceSettings ao_settings;
  ao_settings.rays = o.ao_rays;
  // The same AO from the obscurance estimator: step rho, no colour bleeding, dmax = distance.
  RenderSettings obs_render = render;
  obs_render.integrator = "obscurance";
  ObscuranceSettings obs_settings = ao_settings;
  obs_settings.rho = "step";
  obs_settings.color_bleeding = false;
  obs_settings.dmax = o.distance;

  // The renderer's recipe (render_job + AoIntegrator): pixel jitter from the pixel sampler, then
  // at the first hit the AO sampler's set for element hash(pixel, sample), cosine about the
  // shading normal, spawned off the geometric normal, limited to the distance.
  const auto pixel_sampler = make_sampler(o.sampler, o.spp, o.seed);
  const auto ao_sampler = make_sampler(o.sampler, o.ao_rays, mix64(o.seed + 1));
  const uint32_t tiles_x = (o.width + kTileSize - 1) / kTileSize, tiles_y = (o.height + kTileSize - 1) / kTileSize;
  std::vector<uint32_t> tiles;
  for (uint32_t t = 0; t < tiles_x * tiles_y; t += o.tile_stride) tiles.push_back(t);

  auto build_tile = [&](uint32_t tile, TileRays& t) {
    t.camera.clear(), t.ao.clear(), t.ao_sample.clear(), t.batch_first.clear(), t.sample_pixel.clear(), t.samples.clear();
    const uint32_t x0 = (tile % tiles_x) * kTileSize, y0 = (tile / tiles_x) * kTileSize;
    const uint32_t x1 = std::min(x0 + kTileSize, o.width), y1 = std::min(y0 + kTileSize, o.height);
    std::vector<Vec2> u(o.ao_rays);
    for (uint32_t y = y0; y < y1; ++y)
      for (uint32_t x = x0; x < x1; ++x) {
        const uint64_t pixel = uint64_t(y) * o.width + x;
        for (uint32_t s = 0; s < o.spp; ++s) {
          const uint32_t index = uint32_t(t.sample_pixel.size());
          if (index % kBatchSamples == 0) t.batch_first.push_back(uint32_t(t.ao.size()));
          t.sample_pixel.push_back(uint32_t(pixel));
          const Vec2 jitter = pixel_sampler->get_2d(pixel, s, Dim::PixelFilter);
          const Ray ray = pinhole.generate(x + jitter.x, y + jitter.y);
          RTCRayHit rh{};
          rh.ray = to_rtc(ray);
          rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
          t.camera.push_back(rh);
          t.samples.push_back({ray, pixel, s});
          Hit hit;
          if (!rs.intersect(ray, &hit)) continue;
          const SurfacePoint sp = rs.surface(ray, hit);
          const Frame frame(sp.shading_normal);
          ao_sampler->get_2d_unordered_set(hash_combine(pixel, s), Dim::Obscurance, u.data());
          for (uint32_t i = 0; i < o.ao_rays; ++i) {
            t.ao.push_back(to_rtc(spawn_ray(sp.position, sp.geometric_normal, frame.to_world(cosine_hemisphere(u[i])),
                                            o.distance)));
            t.ao_sample.push_back(index);
          }
        }
      }
    t.batch_first.push_back(uint32_t(t.ao.size()));
  };

  // One render batch of a tile on its own (its rays then stay in the cache for every method, as
  // the renderer's do between generating and tracing them).
  auto slice_batch = [](const TileRays& t, size_t b, TileRays& out) {
    const size_t s0 = b * kBatchSamples, s1 = std::min(s0 + kBatchSamples, t.samples.size());
    const uint32_t r0 = t.batch_first[b], r1 = t.batch_first[b + 1];
    out.camera.assign(t.camera.begin() + s0, t.camera.begin() + s1);
    out.samples.assign(t.samples.begin() + s0, t.samples.begin() + s1);
    out.sample_pixel.assign(t.sample_pixel.begin() + s0, t.sample_pixel.begin() + s1);
    out.ao.assign(t.ao.begin() + r0, t.ao.begin() + r1);
    out.ao_sample.resize(r1 - r0);
    for (uint32_t j = r0; j < r1; ++j) out.ao_sample[j - r0] = t.ao_sample[j] - uint32_t(s0);
    out.batch_first = {0, r1 - r0};
  };

  // Per-thread scratch of the methods (sorted orders, packets), reused from tile to tile.
  struct Scratch {
    std::vector<RTCRay> work;
    std::vector<RTCRayHit> camera_work;
    std::vector<uint32_t> order;
    std::vector<RTCRay16> p16;
    std::vector<RTCRay8> p8;
    std::vector<RTCRayHit16> c16;
    std::vector<int, AlignedAllocator<int>> valid;  // Embree wants packet masks aligned like packets
    std::vector<OcclusionStream> streams;           // obscura's, one per render batch
    std::vector<Rgb> aovs;
  };
  tbb::enumerable_thread_specific<Scratch> scratch;

  auto context = [](bool coherent) {
    RTCIntersectContext c;
    rtcInitIntersectContext(&c);
    if (coherent) c.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    return c;
  };
  auto copy_rays = [&](const TileRays& t, Answers&) { scratch.local().work = t.ao; };
  auto read_work = [&](Answers& occ, const std::vector<RTCRay>& work, const uint32_t* order) {
    occ.resize(work.size());
    for (size_t j = 0; j < work.size(); ++j) occ[order ? order[j] : j] = work[j].tfar < 0.0f;
  };
  // Sorted orders of a batch's AO rays: by the Morton code of the origin (in the batch's bounds),
  // optionally with the direction's octant as the most significant bits.
  auto sort_rays = [&](const TileRays& t, bool octant_first) {
    Scratch& s = scratch.local();
    Bounds3 b;
    for (const RTCRay& r : t.ao) b.extend(Vec3(r.org_x, r.org_y, r.org_z));
    const Vec3 lo = b.lo, ext = b.diagonal();
    std::vector<uint64_t> keys(t.ao.size());
    for (size_t j = 0; j < t.ao.size(); ++j) {
      const RTCRay& r = t.ao[j];
      auto q = [](float v, float l, float e) { return uint32_t(e > 0 ? std::min(1023.0f, (v - l) / e * 1024.0f) : 0.0f); };
      uint64_t code = spread_bits(q(r.org_x, lo.x, ext.x)) | spread_bits(q(r.org_y, lo.y, ext.y)) << 1 |
                      spread_bits(q(r.org_z, lo.z, ext.z)) << 2;
      if (octant_first) code |= uint64_t((r.dir_x < 0) | (r.dir_y < 0) << 1 | (r.dir_z < 0) << 2) << 30;
      keys[j] = code << 32 | j;
    }
    std::sort(keys.begin(), keys.end());
    s.order.resize(keys.size());
    s.work.resize(keys.size());
    for (size_t j = 0; j < keys.size(); ++j) s.order[j] = uint32_t(keys[j]), s.work[j] = t.ao[uint32_t(keys[j])];
  };
  // Within each render batch, the rays grouped by direction octant (a counting sort).
  auto octant_sort_batches = [&](const TileRays& t) {
    Scratch& s = scratch.local();
    s.order.clear();
    for (size_t b = 0; b + 1 < t.batch_first.size(); ++b)
      for (int oct = 0; oct < 8; ++oct)
        for (uint32_t j = t.batch_first[b]; j < t.batch_first[b + 1]; ++j) {
          const RTCRay& r = t.ao[j];
          if (((r.dir_x < 0) | (r.dir_y < 0) << 1 | (r.dir_z < 0) << 2) == oct) s.order.push_back(j);
        }
    s.work.resize(s.order.size());
    for (size_t j = 0; j < s.order.size(); ++j) s.work[j] = t.ao[s.order[j]];
  };
  auto make_packets16 = [&](const std::vector<RTCRay>& rays) {
    Scratch& s = scratch.local();
    const size_t n = rays.size(), packets = (n + 15) / 16;
    s.p16.resize(packets);
    s.valid.resize(packets * 16);
    for (size_t p = 0; p < packets; ++p) to_packet<16>(rays.data(), p * 16, n, s.p16[p], &s.valid[p * 16]);
  };
  auto read_packets16 = [&](Answers& occ, size_t n, const uint32_t* order) {
    Scratch& s = scratch.local();
    occ.resize(n);
    for (size_t j = 0; j < n; ++j) occ[order ? order[j] : j] = packet_occluded<16>(s.p16[j / 16], int(j % 16));
  };

  std::vector<Method> methods;
  // Camera rays (closest hit, unlimited): single rays, streams of a batch, packets of 16.
  auto read_camera = [&](Answers& a) {
    const std::vector<RTCRayHit>& w = scratch.local().camera_work;
    a.resize(w.size());
    for (size_t j = 0; j < w.size(); ++j) a[j] = w[j].hit.geomID == RTC_INVALID_GEOMETRY_ID ? 0 : 1 + w[j].hit.primID;
  };
  methods.push_back({"camera rays: rtcIntersect1", true,
                     [&](const TileRays& t, Answers&) { scratch.local().camera_work = t.camera; },
                     [&](const TileRays&, Answers& a) {
                       RTCIntersectContext c = context(false);
                       for (RTCRayHit& rh : scratch.local().camera_work) rtcIntersect1(plain, &c, &rh);
                       read_camera(a);
                     }});
  methods.push_back({"camera rays: rtcIntersect1M coherent", true,
                     [&](const TileRays& t, Answers&) { scratch.local().camera_work = t.camera; },
                     [&](const TileRays&, Answers& a) {
                       RTCIntersectContext c = context(true);
                       std::vector<RTCRayHit>& w = scratch.local().camera_work;
                       for (size_t i = 0; i < w.size(); i += kBatchSamples)
                         rtcIntersect1M(plain, &c, &w[i], unsigned(std::min(kBatchSamples, w.size() - i)), sizeof(RTCRayHit));
                       read_camera(a);
                     }});
  for (const bool coherent : {false, true})
    methods.push_back({std::string("camera rays: rtcIntersect16 ") + (coherent ? "coherent" : "incoherent") + " packets",
                       true,
                       [&](const TileRays& t, Answers&) {
                         Scratch& s = scratch.local();
                         const size_t n = t.camera.size(), packets = (n + 15) / 16;
                         s.c16.resize(packets);
                         s.valid.resize(packets * 16);
                         std::vector<RTCRay> rays(n);
                         for (size_t j = 0; j < n; ++j) rays[j] = t.camera[j].ray;
                         for (size_t p = 0; p < packets; ++p) {
                           to_packet<16>(rays.data(), p * 16, n, s.c16[p].ray, &s.valid[p * 16]);
                           for (int i = 0; i < 16; ++i) s.c16[p].hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
                         }
                       },
                       [&, coherent](const TileRays& t, Answers& a) {
                         Scratch& s = scratch.local();
                         RTCIntersectContext c = context(coherent);
                         for (size_t p = 0; p < s.c16.size(); ++p) rtcIntersect16(&s.valid[p * 16], plain, &c, &s.c16[p]);
                         a.resize(t.camera.size());
                         for (size_t j = 0; j < a.size(); ++j) {
                           const RTCHit16& h = s.c16[j / 16].hit;
                           a[j] = h.geomID[j % 16] == RTC_INVALID_GEOMETRY_ID ? 0 : 1 + h.primID[j % 16];
                         }
                       }});
  const size_t first_ao = methods.size();
  methods.push_back({"rtcOccluded1, renderer's order", false, copy_rays, [&](const TileRays&, Answers& occ) {
                       RTCIntersectContext c = context(false);
                       std::vector<RTCRay>& w = scratch.local().work;
                       for (RTCRay& r : w) rtcOccluded1(plain, &c, &r);
                       read_work(occ, w, nullptr);
                     }});
  for (const bool coherent : {false, true})
    methods.push_back({std::string("rtcOccluded1M ") + (coherent ? "coherent" : "incoherent") + "",
                       false, copy_rays, [&, coherent](const TileRays& t, Answers& occ) {
                         RTCIntersectContext c = context(coherent);
                         std::vector<RTCRay>& w = scratch.local().work;
                         for (size_t b = 0; b + 1 < t.batch_first.size(); ++b)
                           rtcOccluded1M(plain, &c, &w[t.batch_first[b]], t.batch_first[b + 1] - t.batch_first[b],
                                         sizeof(RTCRay));
                         read_work(occ, w, nullptr);
                       }});
  methods.push_back({"rtcOccluded16, consecutive rays", false,
                     [&](const TileRays& t, Answers&) { make_packets16(t.ao); },
                     [&](const TileRays& t, Answers& occ) {
                       Scratch& s = scratch.local();
                       RTCIntersectContext c = context(false);
                       for (size_t p = 0; p < s.p16.size(); ++p) rtcOccluded16(&s.valid[p * 16], plain, &c, &s.p16[p]);
                       read_packets16(occ, t.ao.size(), nullptr);
                     }});
  methods.push_back({"rtcOccluded8, consecutive rays", false,
                     [&](const TileRays& t, Answers&) {
                       Scratch& s = scratch.local();
                       const size_t n = t.ao.size(), packets = (n + 7) / 8;
                       s.p8.resize(packets);
                       s.valid.resize(packets * 8);
                       for (size_t p = 0; p < packets; ++p) to_packet<8>(t.ao.data(), p * 8, n, s.p8[p], &s.valid[p * 8]);
                     },
                     [&](const TileRays& t, Answers& occ) {
                       Scratch& s = scratch.local();
                       RTCIntersectContext c = context(false);
                       for (size_t p = 0; p < s.p8.size(); ++p) rtcOccluded8(&s.valid[p * 8], plain, &c, &s.p8[p]);
                       occ.resize(t.ao.size());
                       for (size_t j = 0; j < t.ao.size(); ++j) occ[j] = packet_occluded<8>(s.p8[j / 8], int(j % 8));
                     }});
  for (const bool coherent : {false, true}) {
    methods.push_back({std::string("rtcOccluded16 ") + (coherent ? "coherent" : "incoherent") +
                           ", octant-sorted",
                       false,
                       [&](const TileRays& t, Answers&) {
                         octant_sort_batches(t);
                         make_packets16(scratch.local().work);
                       },
                       [&, coherent](const TileRays& t, Answers& occ) {
                         Scratch& s = scratch.local();
                         RTCIntersectContext c = context(coherent);
                         for (size_t p = 0; p < s.p16.size(); ++p) rtcOccluded16(&s.valid[p * 16], plain, &c, &s.p16[p]);
                         read_packets16(occ, t.ao.size(), s.order.data());
                       }});
    methods.push_back({std::string("rtcOccluded1M ") + (coherent ? "coherent" : "incoherent") +
                           ", octant-sorted",
                       false, [&](const TileRays& t, Answers&) { octant_sort_batches(t); },
                       [&, coherent](const TileRays& t, Answers& occ) {
                         Scratch& s = scratch.local();
                         RTCIntersectContext c = context(coherent);
                         for (size_t b = 0; b + 1 < t.batch_first.size(); ++b)
                           rtcOccluded1M(plain, &c, &s.work[t.batch_first[b]], t.batch_first[b + 1] - t.batch_first[b],
                                         sizeof(RTCRay));
                         read_work(occ, s.work, s.order.data());
                       }});
  }
  // Per render batch, each ray appended to the open packet of its direction's octant (a new one
  // once it holds 16), as the rays are generated: the packets of obscura's OcclusionStream, built
  // here from the probe's own rays.
  methods.push_back({"rtcOccluded16, octant-bucketed as generated", false,
                     [&](const TileRays& t, Answers&) {
                       Scratch& s = scratch.local();
                       s.p16.clear();
                       s.valid.clear();
                       s.order.clear();
                       for (size_t b = 0; b + 1 < t.batch_first.size(); ++b) {
                         size_t open[8];
                         std::fill(open, open + 8, size_t(-1));
                         for (uint32_t j = t.batch_first[b]; j < t.batch_first[b + 1]; ++j) {
                           const RTCRay& r = t.ao[j];
                           const int oct = (r.dir_x < 0) | (r.dir_y < 0) << 1 | (r.dir_z < 0) << 2;
                           size_t& p = open[oct];
                           if (p == size_t(-1) || s.valid[p * 16 + 15] == -1) {
                             p = s.p16.size();
                             s.p16.emplace_back();
                             s.valid.resize(s.valid.size() + 16, 0);
                             s.order.resize(s.order.size() + 16, 0);
                           }
                           int lane = 0;
                           while (s.valid[p * 16 + lane] == -1) ++lane;
                           RTCRayN* q = reinterpret_cast<RTCRayN*>(&s.p16[p]);
                           RTCRayN_org_x(q, 16, lane) = r.org_x, RTCRayN_org_y(q, 16, lane) = r.org_y;
                           RTCRayN_org_z(q, 16, lane) = r.org_z, RTCRayN_tnear(q, 16, lane) = r.tnear;
                           RTCRayN_dir_x(q, 16, lane) = r.dir_x, RTCRayN_dir_y(q, 16, lane) = r.dir_y;
                           RTCRayN_dir_z(q, 16, lane) = r.dir_z, RTCRayN_time(q, 16, lane) = 0;
                           RTCRayN_tfar(q, 16, lane) = r.tfar, RTCRayN_mask(q, 16, lane) = ~0u;
                           RTCRayN_id(q, 16, lane) = 0, RTCRayN_flags(q, 16, lane) = 0;
                           s.valid[p * 16 + lane] = -1;
                           s.order[p * 16 + lane] = j;
                         }
                       }
                     },
                     [&](const TileRays& t, Answers& occ) {
                       Scratch& s = scratch.local();
                       RTCIntersectContext c = context(false);
                       for (size_t p = 0; p < s.p16.size(); ++p) rtcOccluded16(&s.valid[p * 16], plain, &c, &s.p16[p]);
                       occ.assign(t.ao.size(), 0);
                       for (size_t j = 0; j < s.valid.size(); ++j)
                         if (s.valid[j] == -1) occ[s.order[j]] = packet_occluded<16>(s.p16[j / 16], int(j % 16));
                     }});
  for (const bool octant : {false, true}) {
    const std::string order = octant ? "octant + Morton-sorted" : "Morton-sorted";
    methods.push_back({"rtcOccluded1, " + order, false, [&, octant](const TileRays& t, Answers&) { sort_rays(t, octant); },
                       [&](const TileRays&, Answers& occ) {
                         Scratch& s = scratch.local();
                         RTCIntersectContext c = context(false);
                         for (RTCRay& r : s.work) rtcOccluded1(plain, &c, &r);
                         read_work(occ, s.work, s.order.data());
                       }});
    methods.push_back({"rtcOccluded1M incoherent, " + order, false,
                       [&, octant](const TileRays& t, Answers&) { sort_rays(t, octant); },
                       [&](const TileRays&, Answers& occ) {
                         Scratch& s = scratch.local();
                         RTCIntersectContext c = context(false);
                         rtcOccluded1M(plain, &c, s.work.data(), unsigned(s.work.size()), sizeof(RTCRay));
                         read_work(occ, s.work, s.order.data());
                       }});
    methods.push_back({"rtcOccluded16, " + order, false,
                       [&, octant](const TileRays& t, Answers&) {
                         sort_rays(t, octant);
                         make_packets16(scratch.local().work);
                       },
                       [&](const TileRays& t, Answers& occ) {
                         Scratch& s = scratch.local();
                         RTCIntersectContext c = context(false);
                         for (size_t p = 0; p < s.p16.size(); ++p) rtcOccluded16(&s.valid[p * 16], plain, &c, &s.p16[p]);
                         read_packets16(occ, t.ao.size(), s.order.data());
                       }});
  }

  // obscura's own pieces on the same rays: its occlusion streams (filled per render batch, as the
  // AO integrator fills them; the push timed apart from the trace) and the AO integrator itself
  // on the tile's camera samples (camera rays, AO ray generation, streams, counting).
  auto fill_streams = [&](const TileRays& t) {
    Scratch& s = scratch.local();
    s.streams.resize(std::max(s.streams.size(), t.batch_first.size()));
    for (size_t b = 0; b + 1 < t.batch_first.size(); ++b) {
      OcclusionStream& stream = s.streams[b];
      stream.clear();
      for (uint32_t j = t.batch_first[b]; j < t.batch_first[b + 1]; ++j) {
        const RTCRay& r = t.ao[j];
        stream.push(Ray{{r.org_x, r.org_y, r.org_z}, {r.dir_x, r.dir_y, r.dir_z}, r.tfar}, j);
      }
    }
  };
  methods.push_back({"obscura OcclusionStream::push alone", false,
                     [](const TileRays&, Answers&) {}, [&](const TileRays& t, Answers&) { fill_streams(t); }, false, false});
  methods.push_back({"obscura RayScene::occluded(OcclusionStream&)", false,
                     [&](const TileRays& t, Answers&) { fill_streams(t); },
                     [&](const TileRays& t, Answers& a) {
                       Scratch& s = scratch.local();
                       a.resize(t.ao.size());
                       for (size_t b = 0; b + 1 < t.batch_first.size(); ++b) {
                         rs.occluded(s.streams[b]);
                         s.streams[b].for_each([&](uint32_t j, bool occluded) { a[j] = occluded; });
                       }
                     },
                     true, false});
  const LightSet lights(rs);
  const IntegratorInputs inputs{rs, lights, render, ao_settings, o.distance, Rgb(0.5f), Rgb(0.5f)};
  const auto ao_integrator = make_integrator("ao", inputs);
  methods.push_back({"obscura AoIntegrator::trace_many (camera rays included)", false,
                     [](const TileRays&, Answers&) {},
                     [&](const TileRays& t, Answers&) {
                       Scratch& s = scratch.local();
                       RayCounts counts;
                       for (size_t i = 0; i < t.samples.size(); i += kBatchSamples) {
                         const size_t n = std::min(kBatchSamples, t.samples.size() - i);
                         s.aovs.assign(n, Rgb(0.0f));
                         ao_integrator->trace_many(&t.samples[i], n, s.aovs.data(), counts);
                       }
                     },
                     false, false});

  // Per method: best pass time (summed over tiles and threads, divided by threads; wall clock and
  // the threads' CPU time, which a loaded machine's preemption does not inflate) and, from the
  // last pass, the answers that differ from the reference method's (rtcIntersect1 for camera
  // rays, rtcOccluded1 for AO rays).
  std::vector<double> best(methods.size(), 1e30), best_cpu(methods.size(), 1e30);
  std::vector<uint64_t> mismatches(methods.size(), 0);
  uint64_t ao_rays = 0, camera_rays = 0;
  std::vector<float> probe_image(size_t(o.width) * o.height, 0.0f);
  std::vector<uint8_t> probed(probe_image.size(), 0);
  struct RenderTiming {
    double wall = 1e30, cpu = 1e30;  // best of the rounds; cpu: the process's, over the threads
    uint64_t rays = 0;
  } ao_timing, obs_timing;
  RenderResult ao_result;
  auto timed_render = [&](const RenderSettings& r, const ObscuranceSettings& s, RenderTiming& timing) {
    const double c0 = process_cpu_seconds();
    RenderResult result = render_image(rs, camera, r, s, nullptr);
    timing.cpu = std::min(timing.cpu, (process_cpu_seconds() - c0) / threads);
    timing.wall = std::min(timing.wall, result.seconds);
    timing.rays = result.rays.obscurance;
    return result;
  };
  for (uint32_t round = 0; round < o.repeat; ++round) {
    struct Local {
      TileRays tile, batch;
      std::vector<double> seconds, cpu;
      std::vector<uint64_t> mismatches;
      Answers camera_reference, ao_reference, answers;
      uint64_t ao = 0, camera = 0;
    };
    tbb::enumerable_thread_specific<Local> locals([&] {
      Local l;
      l.seconds.assign(methods.size(), 0);
      l.cpu.assign(methods.size(), 0);
      l.mismatches.assign(methods.size(), 0);
      return l;
    });
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, tiles.size(), 1), [&](const tbb::blocked_range<size_t>& r) {
        Local& l = locals.local();
        for (size_t ti = r.begin(); ti != r.end(); ++ti) {
          build_tile(tiles[ti], l.tile);
          l.ao += l.tile.ao.size();
          l.camera += l.tile.camera.size();
          for (size_t b = 0; b + 1 < l.tile.batch_first.size(); ++b) {
            slice_batch(l.tile, b, l.batch);
            for (size_t m = 0; m < methods.size(); ++m) {
              methods[m].prepare(l.batch, l.answers);
              const double c0 = thread_cpu_seconds();
              const auto t0 = Clock::now();
              methods[m].run(l.batch, l.answers);
              l.seconds[m] += std::chrono::duration<double>(Clock::now() - t0).count();
              l.cpu[m] += thread_cpu_seconds() - c0;
              if (m == 0) {
                l.camera_reference = l.answers;
              } else if (m == first_ao) {
                l.ao_reference = l.answers;
                // The AO image from rtcOccluded1's answers: open rays / rays per sample, averaged.
                std::vector<uint32_t> open(l.batch.sample_pixel.size(), 0);
                for (size_t j = 0; j < l.answers.size(); ++j) open[l.batch.ao_sample[j]] += !l.answers[j];
                for (size_t s = 0; s < open.size(); ++s) {
                  const uint32_t px = l.batch.sample_pixel[s];
                  probed[px] = 1;
                  if (round == 0) probe_image[px] += float(open[s]) / o.ao_rays;
                }
              } else if (methods[m].answers) {
                const Answers& reference = methods[m].camera ? l.camera_reference : l.ao_reference;
                for (size_t j = 0; j < l.answers.size(); ++j) l.mismatches[m] += l.answers[j] != reference[j];
              }
            }
          }
        }
      });
    });
    std::vector<double> seconds(methods.size(), 0), cpu(methods.size(), 0);
    std::fill(mismatches.begin(), mismatches.end(), 0);
    ao_rays = camera_rays = 0;
    for (const Local& l : locals) {
      for (size_t m = 0; m < methods.size(); ++m)
        seconds[m] += l.seconds[m], cpu[m] += l.cpu[m], mismatches[m] += l.mismatches[m];
      ao_rays += l.ao, camera_rays += l.camera;
    }
    for (size_t m = 0; m < methods.size(); ++m)
      best[m] = std::min(best[m], seconds[m] / threads), best_cpu[m] = std::min(best_cpu[m], cpu[m] / threads);
    // obscura's renders of the whole image, between the probe's passes.
    if (!o.renders) continue;
    ao_result = timed_render(render, ao_settings, ao_timing);
    timed_render(obs_render, obs_settings, obs_timing);
    std::fprintf(stderr, "round %u: ao render %.3f s, obscurance render %.3f s (wall, the last)\n", round + 1,
                 ao_result.seconds, obs_timing.wall);
  }
  // Validation: obscura's AO image against the one rebuilt from rtcOccluded1's answers.
  uint64_t differing = 0, compared = 0;
  double max_diff = 0;
  for (size_t px = 0; px < probe_image.size() && o.renders; ++px) {
    if (!probed[px]) continue;
    ++compared;
    const double d = std::fabs(double(probe_image[px]) / o.spp - ao_result.image.layers[0].pixels[px].r);
    max_diff = std::max(max_diff, d);
    differing += d > 1e-6;
  }
  const bool all_tiles = o.tile_stride == 1;
  const bool valid = differing == 0 && (!all_tiles || !o.renders || ao_rays == ao_timing.rays);

  // "vs best": rays per CPU second against the best AO method's (wall-clock ratios beside it).
  double best_rate = 0, best_wall_rate = 0;
  for (size_t m = first_ao; m < methods.size(); ++m)
    if (methods[m].embree)
      best_rate = std::max(best_rate, ao_rays / best_cpu[m]), best_wall_rate = std::max(best_wall_rate, ao_rays / best[m]);
  std::printf("| method | rays | CPU s | Mrays/CPU-s | vs best Embree | wall s | vs best (wall) | answers != reference |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|\n");
  auto row = [&](const std::string& method, uint64_t rays, double cpu, double wall, const std::string& diff, bool ratio) {
    auto pct = [&](double r) { return ratio ? std::to_string(int(std::lround(100.0 * r))) + "%" : std::string(); };
    std::printf("| %s | %llu | %.3f | %.2f | %s | %.3f | %s | %s |\n", method.c_str(), static_cast<unsigned long long>(rays),
                cpu, rays / cpu / 1e6, pct(rays / cpu / best_rate).c_str(), wall, pct(rays / wall / best_wall_rate).c_str(),
                diff.c_str());
  };
  for (size_t m = 0; m < methods.size(); ++m)
    row(methods[m].name, methods[m].camera ? camera_rays : ao_rays, best_cpu[m], best[m],
        m == 0 || m == first_ao ? "(reference)" : methods[m].answers ? std::to_string(mismatches[m]) : "",
        !methods[m].camera);
  if (o.renders) {
    row("obscura render --integrator ao (AO rays / whole render)", ao_timing.rays, ao_timing.cpu, ao_timing.wall, "", true);
    row("obscura render --rho step --color-bleeding off (AO rays / whole render)", obs_timing.rays, obs_timing.cpu,
        obs_timing.wall, "", true);
  }
  std::printf("\n%s, %zu triangles, %ux%u, %u spp x %u AO rays, distance %g, sampler %s, seed %llu, threads %d, tiles %zu of %u, "
              "best of %u rounds; obscura AO image vs rtcOccluded1's: %llu of %llu pixels differ (max %.3g); "
              "validation %s\n",
              o.scene.c_str(), scene.triangle_count(), o.width, o.height, o.spp, o.ao_rays, o.distance, o.sampler.c_str(), (unsigned long long)o.seed, threads,
              tiles.size(), tiles_x * tiles_y, o.repeat, (unsigned long long)differing, (unsigned long long)compared,
              max_diff, valid ? "passed" : "FAILED");
  return valid ? 0 : 1;
}

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "obscura_ao_probe: error: %s\n", e.what());
    return 1;
  }
}
