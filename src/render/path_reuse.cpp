#include "render/path_reuse.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "accel/ray_scene.h"
#include "core/error.h"
#include "core/frame.h"
#include "geometry/lobes.h"
#include "geometry/phong_lobe.h"
#include "render/light_set.h"
#include "render/path_tracer.h"
#include "render/pinhole_camera.h"
#include "render/reprojection.h"
#include "sampling/hash.h"
#include "sampling/sampler.h"
#include "sampling/warp.h"
#include "scene/scene_at_frame.h"

namespace obscura {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

constexpr float kInvPi = 0.318309886183791f;
constexpr uint32_t kRowsPerChunk = 8;  // natives traced, shaded and added per chunk of image rows
enum Aov { kFinal, kDirect, kIndirect, kAovs };

// A frame's own seed: frames are independent estimates (as camera obscurance reuse seeds them).
uint64_t frame_seed(uint64_t seed, int frame) { return hash_combine(seed, uint64_t(int64_t(frame))); }

// One eye of the animation, with what the point density through its pinhole needs.
struct Eye {
  Eye(const Camera& c, uint32_t w, uint32_t h)
      : pinhole(c, w, h), projection(c, w, h), position(c.position), forward(normalize(c.look_at - c.position)) {
    pixel_area = dot(pinhole.right(), pinhole.right());
  }
  PinholeCamera pinhole;
  CameraProjection projection;
  Vec3 position, forward;
  float pixel_area;  // of one pixel on the image plane at unit distance

  // The area density (up to the image's pixel count, common to every eye) with which a uniform
  // sample of this image finds the point p of normal ng: cos_x / (d^2 cos^3(theta) pixel_area).
  float point_density(Vec3 p, Vec3 ng) const {
    const Vec3 d = position - p;
    const float d2 = dot(d, d), dist = std::sqrt(d2);
    const float cos_x = dot(ng, d) / dist, cos_eye = -dot(forward, d) / dist;
    if (!(cos_x > 0) || !(cos_eye > 0)) return 0;
    return cos_x / (d2 * cos_eye * cos_eye * cos_eye * pixel_area);
  }
};

// A point or directional light's arrival at a native hit: its direction and irradiance (0 when
// occluded or behind the surface).
struct DeltaArrival {
  Vec3 dir;
  Rgb irradiance;
};

// What a native first hit keeps to be shaded again from any eye.
struct NativeHit {
  bool hit = false;
  bool finite = true;
  uint32_t pixel = 0;
  Vec3 p, ng, ns;  // normals on the native eye's side
  uint32_t material = 0;
  Rgb tint{0.0f}, emission{0.0f};
  Vec3 light_dir;  // the area-light sample: unweighted radiance and solid-angle pdf (0: none)
  Rgb light_radiance{0.0f};
  float light_pdf = 0;
  bool lobe_sampled = false;  // a diffuse or glossy lobe was chosen and its direction leaves the surface
  Vec3 bsdf_dir;
  PathContinuation bsdf;
  Rgb native_only[kAovs] = {Rgb(0.0f), Rgb(0.0f), Rgb(0.0f)};  // a mirror, glass or translucent lobe's path
};

// The reflection lobes (diffuse and glossy) that reuse re-shades for another eye: the BRDF
// towards `wo` and the density with which an eye looking along -wo samples `wi` (lobe choice by
// fraction included, so the two lobes mix).
struct ReflectionLobes {
  const Material& m;
  Rgb tint;
  Vec3 ns;
  Rgb brdf(Vec3 wo, Vec3 wi) const {
    if (!(dot(wi, ns) > 0)) return Rgb(0.0f);
    Rgb f = tint * (m.diffuse * kInvPi);
    if (m.glossy > 0) f += m.glossy_color * (m.glossy * PhongLobe(m.glossy_exponent).eval(wo, wi, ns));
    return f;
  }
  float density(Vec3 wo, Vec3 wi) const {
    float q = m.diffuse * std::max(0.0f, dot(wi, ns)) * kInvPi;
    if (m.glossy > 0) q += m.glossy * PhongLobe(m.glossy_exponent).pdf(wo, wi, ns);
    return q;
  }
};

// One shaded sample for one target frame.
struct Splat {
  bool landed = false;
  uint32_t pixel = 0;
  Rgb value[kAovs];
};

bool finite(const Rgb* v) {
  for (int a = 0; a < kAovs; ++a)
    if (!v[a].is_finite()) return false;
  return true;
}

class PathReuse final : public FrameRenderer {
 public:
  PathReuse(const FrameRendererInputs& in, PathReuseWeighting weighting)
      : in_(in), weighting_(weighting), still_(scene_at_frame(in.scene, in.first_frame)) {
    validate(in_.render);
    scene_ = std::make_unique<RayScene>(in_.device, still_);
    lights_ = std::make_unique<LightSet>(*scene_);
    pixels_ = size_t(in_.render.width) * in_.render.height;
    delta_lights_ = still_.point_lights.size() + still_.directional_lights.size();
  }

  FrameRender render(int frame, Progress* progress) override {
    if (frame < in_.first_frame || frame > in_.last_frame || frame <= last_asked_)
      throw InputError("", "--frame", "frame " + std::to_string(frame) + " is not after the last frame asked, inside " +
                                          std::to_string(in_.first_frame) + " to " + std::to_string(in_.last_frame));
    last_asked_ = frame;
    while (!sums_.empty() && sums_.begin()->first < frame) sums_.erase(sums_.begin());
    const int n = int(in_.reuse_frames);
    const int hi = std::min(in_.last_frame, frame + n);
    const int from = std::max({in_.first_frame, frame - n, traced_up_to_ + 1});
    if (progress) {
      progress->done = 0;
      progress->total = uint64_t(pixels_) * uint64_t(std::max(0, hi - from + 1));
    }
    RayCounts extra_rays;
    double extra_seconds = 0;
    uint64_t extra_dropped = 0;
    size_t peak = current_bytes();
    for (int g = from; g <= hi; ++g) {
      const auto start = Clock::now();
      RayCounts rays;
      uint64_t dropped = 0;
      trace_native_frame(g, frame, progress, rays, dropped, peak);
      traced_up_to_ = g;
      if (g >= frame) {
        FrameSums& s = sums(g);
        s.rays += rays;
        s.seconds += seconds_since(start);
        s.dropped += dropped;
      } else {  // traced after a restart only for its neighbours: paid for by this frame
        extra_rays += rays;
        extra_seconds += seconds_since(start);
        extra_dropped += dropped;
      }
    }
    FrameSums& s = sums(frame);
    FrameRender out;
    out.result = image_of(s);
    out.result.rays += extra_rays;
    out.result.seconds += extra_seconds;
    out.result.dropped_samples += extra_dropped;
    out.reuse.native_samples = uint64_t(pixels_) * in_.render.spp;
    const size_t bins = size_t(2) * in_.reuse_frames * in_.render.spp + 1;
    out.reuse.reused_per_pixel_histogram.assign(bins, 0);
    for (uint32_t r : s.reused) {
      out.reuse.reused_samples += r;
      ++out.reuse.reused_per_pixel_histogram[std::min<size_t>(r, bins - 1)];
    }
    out.reuse.peak_cache_bytes = peak;
    sums_.erase(frame);
    return out;
  }

 private:
  // A frame's sums while its group is active.
  struct FrameSums {
    explicit FrameSums(size_t pixels) : value(pixels * kAovs), landed(pixels, 0), native_hits(pixels, 0), reused(pixels, 0) {}
    std::vector<Rgb> value;  // per pixel and AOV: mis, the weighted sum; havran, the plain sum
    std::vector<uint32_t> landed, native_hits, reused;  // samples landed (native and reused), native hits, reused
    RayCounts rays;
    double seconds = 0;
    uint64_t dropped = 0;
    size_t bytes() const { return value.size() * sizeof(Rgb) + 3 * landed.size() * sizeof(uint32_t); }
  };

  FrameSums& sums(int frame) {
    auto it = sums_.find(frame);
    if (it == sums_.end()) it = sums_.emplace(frame, FrameSums(pixels_)).first;
    return it->second;
  }
  size_t current_bytes() const {
    size_t b = 0;
    for (const auto& [f, s] : sums_) b += s.bytes();
    return b;
  }

  const Eye& eye(int frame) {
    auto it = eyes_.find(frame);
    if (it != eyes_.end()) return *it->second;
    const Camera c = camera_at_frame(in_.scene, frame).value_or(in_.rest_camera);  // no posed copy of the scene
    return *eyes_.emplace(frame, std::make_unique<Eye>(c, in_.render.width, in_.render.height)).first->second;
  }

  RenderResult image_of(const FrameSums& s) const {
    RenderResult r;
    r.image = Image(int(in_.render.width), int(in_.render.height));
    for (const std::string& name : PathTracer::aovs()) r.image.add_layer(name);
    const float inv_spp = 1.0f / float(in_.render.spp);
    for (size_t p = 0; p < pixels_; ++p) {
      // havran: the mean of the samples that landed, times the share of native samples that hit
      // (reprojected samples only land on surfaces, so without it silhouettes would brighten).
      float scale = inv_spp;
      if (weighting_ == PathReuseWeighting::kHavran)
        scale = s.landed[p] > 0 ? float(s.native_hits[p]) * inv_spp / float(s.landed[p]) : 0.0f;
      for (int a = 0; a < kAovs; ++a)
        r.image.layers[a].pixels[p] = Rgb(s.value[p * kAovs + a].r * scale, s.value[p * kAovs + a].g * scale,
                                          s.value[p * kAovs + a].b * scale);
    }
    r.rays = s.rays;
    r.seconds = s.seconds;
    r.dropped_samples = s.dropped;
    return r;
  }

  NativeHit trace_hit(const PathTracer& pt, const Sampler& sampler, const Eye& e, uint32_t pixel, uint32_t sample,
                      DeltaArrival* arrivals, RayCounts& counts) const {
    NativeHit h;
    h.pixel = pixel;
    const uint32_t x = pixel % in_.render.width, y = pixel / in_.render.width;
    const Vec2 jitter = sampler.get_2d(pixel, sample, Dim::PixelFilter);
    const Ray ray = e.pinhole.generate(x + jitter.x, y + jitter.y);
    ++counts.camera;
    Hit hit;
    if (!scene_->intersect(ray, &hit)) return h;
    h.hit = true;
    const SurfacePoint sp = scene_->surface(ray, hit);
    const Material& m = scene_->material(sp.material);
    h.p = sp.position, h.ng = sp.geometric_normal, h.ns = sp.shading_normal, h.material = sp.material;
    for (size_t i = 0; i < delta_lights_; ++i) arrivals[i] = {Vec3(0, 1, 0), Rgb(0.0f)};
    if (!m.two_sided && !sp.front_face) return h;  // black from behind
    if (m.is_emissive() && sp.front_face) h.emission = m.emission;
    h.tint = m.tint(sp.uv);
    const Vec3 wo = -ray.direction;
    const bool reflects = m.diffuse > 0 || m.glossy > 0;
    if (reflects) {
      if (lights_->has_area_lights()) {
        const LightPointSample ls = lights_->sample_area(sampler.get_1d(pixel, sample, Dim::LightSelect),
                                                         sampler.get_2d(pixel, sample, Dim::LightPoint));
        const Vec3 d = ls.point - h.p;
        const float dist2 = dot(d, d);
        const Vec3 wi = d / std::sqrt(dist2);
        const float cos_l = -dot(wi, ls.normal);
        if (dot(wi, h.ns) > 0 && cos_l > 0 && dot(wi, h.ng) > 0) {
          ++counts.shadow;
          h.light_dir = wi;
          h.light_pdf = ls.pdf_area * dist2 / cos_l;
          if (!scene_->occluded(spawn_ray_to(h.p, h.ng, ls.point))) h.light_radiance = ls.emission;
        }
      }
      size_t i = 0;
      for (const PointLight& light : still_.point_lights) {
        const Vec3 d = light.position - h.p;
        const float dist2 = dot(d, d);
        const Vec3 wi = d / std::sqrt(dist2);
        DeltaArrival& a = arrivals[i++];
        a.dir = wi;
        if (dot(wi, h.ns) <= 0 || dot(wi, h.ng) <= 0) continue;
        ++counts.shadow;
        if (!scene_->occluded(spawn_ray_to(h.p, h.ng, light.position))) a.irradiance = light.intensity / dist2;
      }
      for (const DirectionalLight& light : still_.directional_lights) {
        DeltaArrival& a = arrivals[i++];
        a.dir = -light.direction;
        if (dot(a.dir, h.ns) <= 0 || dot(a.dir, h.ng) <= 0) continue;
        ++counts.shadow;
        if (!scene_->occluded(spawn_ray(h.p, h.ng, a.dir))) a.irradiance = light.irradiance;
      }
    }
    // The lobe by the same numbers the path tracer would use at this first hit.
    const Lobe lobe = choose_lobe(m.lobe_fractions(), sampler.get_1d(pixel, sample, Dim::LobeChoice));
    const Vec2 u = sampler.get_2d(pixel, sample, Dim::BsdfDirection);
    if (lobe == Lobe::kDiffuse || lobe == Lobe::kGlossy) {
      const Vec3 dir = lobe == Lobe::kDiffuse ? Frame(h.ns).to_world(cosine_hemisphere(u))
                                              : PhongLobe(m.glossy_exponent).sample(wo, h.ns, u);
      if (dot(dir, h.ns) > 0 && dot(dir, h.ng) > 0) {
        h.lobe_sampled = true;
        h.bsdf_dir = dir;
        ++counts.bounce;
        h.bsdf = pt.continue_path(spawn_ray(h.p, h.ng, dir), pixel, sample, counts);
      }
    } else if (lobe != Lobe::kAbsorbed) {
      pt.trace_reflected(ray, pixel, sample, h.native_only, counts);
    }
    return h;
  }

  // Shades hit h (native to frame g, the eyes of [g - 2n, g + 2n] at eyes[k - lo]) for target t.
  void shade(const NativeHit& h, const DeltaArrival* arrivals, int g, int t, int lo, const std::vector<const Eye*>& eyes,
             const std::vector<float>& density, const std::vector<std::optional<uint32_t>>& pixel_in, Splat& out) const {
    const Material& m = scene_->material(h.material);
    const ReflectionLobes lobes{m, h.tint, h.ns};
    const Eye& te = *eyes[t - lo];
    const Vec3 wo_t = normalize(te.position - h.p);
    out.landed = true;
    out.pixel = *pixel_in[t - lo];
    for (Rgb& v : out.value) v = Rgb(0.0f);
    const bool native = t == g;
    auto add = [&](Aov a, Rgb v) {
      out.value[kFinal] += v;
      out.value[a] += v;
    };
    if (weighting_ == PathReuseWeighting::kHavran) {
      // As if frame t's eye had drawn this sample: its own densities, whatever drew it.
      add(kDirect, h.emission);
      for (size_t i = 0; i < delta_lights_; ++i)
        add(kDirect, lobes.brdf(wo_t, arrivals[i].dir) * arrivals[i].irradiance * dot(arrivals[i].dir, h.ns));
      if (h.light_pdf > 0)
        add(kDirect, lobes.brdf(wo_t, h.light_dir) * h.light_radiance *
                         (dot(h.light_dir, h.ns) / (h.light_pdf + lobes.density(wo_t, h.light_dir))));
      if (h.lobe_sampled) {
        const float q = lobes.density(wo_t, h.bsdf_dir);
        if (q > 0) {
          const Rgb f = lobes.brdf(wo_t, h.bsdf_dir) * dot(h.bsdf_dir, h.ns);
          add(kDirect, f * h.bsdf.emitted / (q + h.bsdf.emitter_light_pdf));
          add(kIndirect, f * h.bsdf.beyond / q);
        }
      }
      for (int a = 0; a < kAovs; ++a) out.value[a] += h.native_only[a];
      return;
    }
    // mis: the balance heuristic over the eyes of t's group and both techniques, each eye's
    // density of the point zero where it does not see it.
    const int n = int(in_.reuse_frames);
    const int e0 = std::max(in_.first_frame, t - n), e1 = std::min(in_.last_frame, t + n);
    const float g_t = density[t - lo];
    float point_sum = 0;
    for (int e = e0; e <= e1; ++e) point_sum += density[e - lo];
    auto direction_sum = [&](Vec3 wi, float light_pdf) {
      float sum = 0;
      for (int e = e0; e <= e1; ++e) {
        const float ge = density[e - lo];
        if (ge > 0) sum += ge * (light_pdf + lobes.density(normalize(eyes[e - lo]->position - h.p), wi));
      }
      return sum;
    };
    const float share = g_t / point_sum;  // of view-independent and delta-light terms
    add(kDirect, h.emission * share);
    for (size_t i = 0; i < delta_lights_; ++i)
      add(kDirect, lobes.brdf(wo_t, arrivals[i].dir) * arrivals[i].irradiance * (dot(arrivals[i].dir, h.ns) * share));
    if (h.light_pdf > 0 && !h.light_radiance.is_black())
      add(kDirect, lobes.brdf(wo_t, h.light_dir) * h.light_radiance *
                       (dot(h.light_dir, h.ns) * g_t / direction_sum(h.light_dir, h.light_pdf)));
    if (h.lobe_sampled) {
      const Rgb f = lobes.brdf(wo_t, h.bsdf_dir) * dot(h.bsdf_dir, h.ns);
      if (!h.bsdf.emitted.is_black()) add(kDirect, f * h.bsdf.emitted * (g_t / direction_sum(h.bsdf_dir, h.bsdf.emitter_light_pdf)));
      if (!h.bsdf.beyond.is_black()) add(kIndirect, f * h.bsdf.beyond * (g_t / direction_sum(h.bsdf_dir, 0)));
    }
    // Mirror, glass and translucent paths: no other eye draws the same direction.
    if (native)
      for (int a = 0; a < kAovs; ++a) out.value[a] += h.native_only[a];
  }

  void trace_native_frame(int g, int first_target, Progress* progress, RayCounts& rays, uint64_t& dropped, size_t& peak) {
    const int n = int(in_.reuse_frames);
    const bool mis = weighting_ == PathReuseWeighting::kMis;
    // Eyes whose densities the weights need: the targets' groups (mis), or the targets (havran).
    const int reach = mis ? 2 * n : n;
    const int lo = std::max(in_.first_frame, g - reach), hi = std::min(in_.last_frame, g + reach);
    const int t0 = std::max({in_.first_frame, g - n, first_target}), t1 = std::min(in_.last_frame, g + n);
    std::vector<const Eye*> eyes;
    for (int e = lo; e <= hi; ++e) eyes.push_back(&eye(e));
    while (!eyes_.empty() && eyes_.begin()->first < lo) eyes_.erase(eyes_.begin());
    for (int t = t0; t <= t1; ++t) sums(t);
    RenderSettings settings = in_.render;
    settings.seed = frame_seed(in_.render.seed, g);
    const IntegratorInputs inputs{*scene_, *lights_, settings, in_.obscurance, 1.0f, Rgb(0.0f), Rgb(0.0f)};
    const PathTracer pt(inputs);
    const auto sampler = make_sampler(settings.sampler, settings.spp, settings.seed);
    const Eye& native_eye = *eyes[g - lo];
    const uint32_t w = in_.render.width, spp = in_.render.spp;
    const size_t targets = size_t(t1 - t0 + 1), window = size_t(hi - lo + 1);
    tbb::task_arena arena(in_.render.threads > 0 ? int(in_.render.threads) : tbb::task_arena::automatic);
    std::vector<NativeHit> hits;
    std::vector<DeltaArrival> arrivals;
    std::vector<Splat> splats;
    std::vector<RayCounts> chunk_rays;
    for (uint32_t y0 = 0; y0 < in_.render.height; y0 += kRowsPerChunk) {
      if (progress && progress->cancel.load(std::memory_order_relaxed)) throw Cancelled();
      const uint32_t rows = std::min(kRowsPerChunk, in_.render.height - y0);
      const size_t count = size_t(rows) * w * spp;
      hits.assign(count, NativeHit{});
      arrivals.assign(count * delta_lights_, DeltaArrival{});
      splats.assign(count * targets, Splat{});
      chunk_rays.assign(rows * size_t(w), RayCounts{});
      // Per pixel in parallel: its samples traced, then shaded for every target; rays counted
      // per pixel and summed in order, so the counts do not depend on threads either.
      arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, size_t(rows) * w), [&](const tbb::blocked_range<size_t>& r) {
          std::vector<float> density(window);
          std::vector<std::optional<uint32_t>> pixel_in(window);
          for (size_t local = r.begin(); local != r.end(); ++local) {
            const uint32_t pixel = uint32_t(y0 * w + local);
            RayCounts& c = chunk_rays[local];
            for (uint32_t s = 0; s < spp; ++s) {
              const size_t i = local * spp + s;
              NativeHit& h = hits[i];
              DeltaArrival* a = delta_lights_ ? &arrivals[i * delta_lights_] : nullptr;
              h = trace_hit(pt, *sampler, native_eye, pixel, s, a, c);
              if (!h.hit) continue;
              for (size_t e = 0; e < window; ++e) {
                const int frame = lo + int(e);
                if (frame == g) {
                  density[e] = native_eye.point_density(h.p, h.ng);
                  pixel_in[e] = pixel;
                  continue;
                }
                pixel_in[e] = reproject(*scene_, eyes[e]->projection, h.p, h.ng, c.reprojection);
                density[e] = pixel_in[e] ? eyes[e]->point_density(h.p, h.ng) : 0.0f;
                if (!(density[e] > 0)) pixel_in[e].reset(), density[e] = 0;
              }
              if (!(density[g - lo] > 0)) density[g - lo] = 1e-30f;  // grazing native hit: keep it native
              for (int t = t0; t <= t1; ++t) {
                if (!pixel_in[t - lo]) continue;
                Splat& sp = splats[i * targets + size_t(t - t0)];
                shade(h, a, g, t, lo, eyes, density, pixel_in, sp);
                if (!finite(sp.value)) {
                  sp.landed = false;
                  h.finite = false;
                }
              }
            }
          }
        });
      });
      // In sample order into the frames' sums: fixed whatever the thread count.
      for (const RayCounts& c : chunk_rays) rays += c;
      for (size_t i = 0; i < count; ++i) {
        const NativeHit& h = hits[i];
        if (!h.finite) ++dropped;
        if (h.hit && h.finite && g >= t0 && g <= t1) ++sums(g).native_hits[h.pixel];
        for (size_t k = 0; k < targets; ++k) {
          const Splat& sp = splats[i * targets + k];
          if (!sp.landed || !h.finite) continue;
          const int t = t0 + int(k);
          FrameSums& s = sums(t);
          for (int a = 0; a < kAovs; ++a) s.value[size_t(sp.pixel) * kAovs + a] += sp.value[a];
          ++s.landed[sp.pixel];
          if (t != g) ++s.reused[sp.pixel];
        }
      }
      peak = std::max(peak, current_bytes() + hits.size() * sizeof(NativeHit) + arrivals.size() * sizeof(DeltaArrival) +
                                splats.size() * sizeof(Splat));
      if (progress) {
        progress->done += uint64_t(rows) * w;
        RayCounts chunk;
        for (const RayCounts& c : chunk_rays) chunk += c;
        progress->rays += chunk.total();
      }
    }
  }

  FrameRendererInputs in_;
  PathReuseWeighting weighting_;
  Scene still_;
  std::unique_ptr<RayScene> scene_;
  std::unique_ptr<LightSet> lights_;
  size_t pixels_ = 0, delta_lights_ = 0;
  std::map<int, FrameSums> sums_;
  std::map<int, std::unique_ptr<Eye>> eyes_;
  int last_asked_ = INT32_MIN, traced_up_to_ = INT32_MIN;
};

}  // namespace

std::optional<std::string> path_reuse_refusal(const FrameRendererInputs& in) {
  if (in.render.integrator != "pathtrace")
    return "havran and mis reuse path-traced camera paths: they are for --integrator pathtrace, not " + in.render.integrator;
  if (in.reuse_frames > kMaxPathReuseFrames)
    return "--reuse-frames " + std::to_string(in.reuse_frames) + " is more than the " +
           std::to_string(kMaxPathReuseFrames) + " that havran and mis allow";
  if (const auto& a = in.scene.animation) {
    for (size_t o = 0; o < in.scene.objects.size(); ++o)
      if (a->moves(o)) return "havran and mis reuse camera paths: the scene must keep its objects still ('" + in.scene.objects[o].name + "' moves)";
    if (!a->point_lights.empty() || !a->directional_lights.empty() || !a->emissions.empty())
      return "havran and mis reuse camera paths: the scene must keep its lights still";
  }
  return std::nullopt;
}

std::unique_ptr<FrameRenderer> make_path_reuse(const FrameRendererInputs& in, PathReuseWeighting weighting) {
  if (const auto why = path_reuse_refusal(in)) throw InputError("", "--reuse", *why);
  return std::make_unique<PathReuse>(in, weighting);
}

}  // namespace obscura
