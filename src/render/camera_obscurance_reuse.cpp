#include "render/camera_obscurance_reuse.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <climits>
#include <cmath>
#include <map>
#include <mutex>
#include <vector>

#include "accel/ray_scene.h"
#include "accel/ray_stream.h"
#include "core/error.h"
#include "render/ambient_term.h"
#include "render/integrator.h"
#include "render/light_set.h"
#include "render/obscurance_integrator.h"
#include "render/pinhole_camera.h"
#include "render/reprojection.h"
#include "sampling/hash.h"
#include "sampling/sampler.h"
#include "scene/scene_at_frame.h"

namespace obscura {

namespace {

constexpr uint32_t kTileSize = 16;
constexpr size_t kBatchSamples = 128;  // as render_job: a batch depends on the tile only
// Reused sums are integers in units of 2^-24 (float's precision at 1): integer addition is
// associative, so sums that tiles on different threads add into one pixel come out the same in
// any order. A sample beyond kMaxSampleValue is dropped like a NaN, so a pixel's sum of up to
// ~10^3 samples stays far inside int64 (2^63 / 2^24 / 2^30 > 500).
constexpr double kFixedScale = 16777216.0;
constexpr double kMaxSampleValue = 1073741824.0;  // 2^30

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A frame's own seed: frames are independent estimates, so their reprojected samples average.
uint64_t frame_seed(uint64_t seed, int frame) { return hash_combine(seed, uint64_t(int64_t(frame))); }

// Whether a first hit's value is the same from every eye on its side: no mirror, glass,
// translucent or alpha lobe (emission, direct light and R IA W are all view-independent).
bool reusable(const Material& m) { return m.is_purely_diffuse() && !m.is_alpha_cut(); }

// The sums of one frame of the active group.
struct FrameBuffers {
  FrameBuffers(size_t pixels, size_t channels)
      : other(pixels * channels, 0.0f),
        diffuse(pixels * channels),
        native_other(pixels, 0),
        native_diffuse(pixels, 0),
        reused(pixels) {}
  std::vector<float> other;                   // native samples not reused (misses, mirrors, glass), per channel
  std::vector<std::atomic<int64_t>> diffuse;  // reusable samples, native and reused, fixed point, per channel
  std::vector<uint32_t> native_other, native_diffuse;  // native samples per pixel, written by the pixel's tile
  std::vector<std::atomic<uint32_t>> reused;           // reused samples landed per pixel
  RayCounts rays;                                      // traced for this frame's eye and reprojected out of it
  double seconds = 0;                                  // of tracing them
  uint64_t dropped = 0;                                // native samples with a NaN or infinite value

  void clear() {
    std::fill(other.begin(), other.end(), 0.0f);
    for (auto& d : diffuse) d.store(0, std::memory_order_relaxed);
    std::fill(native_other.begin(), native_other.end(), 0);
    std::fill(native_diffuse.begin(), native_diffuse.end(), 0);
    for (auto& r : reused) r.store(0, std::memory_order_relaxed);
    rays = RayCounts();
    seconds = 0;
    dropped = 0;
  }
  size_t bytes() const {
    return other.size() * sizeof(float) + diffuse.size() * sizeof(int64_t) +
           (native_other.size() + native_diffuse.size() + reused.size()) * sizeof(uint32_t);
  }
};

class CameraObscuranceReuse final : public FrameRenderer {
 public:
  explicit CameraObscuranceReuse(const FrameRendererInputs& in)
      : in_(in), still_(scene_at_frame(in.scene, in.first_frame)), aovs_(ObscuranceIntegrator::aovs()) {
    validate(in_.render);
    validate(in_.obscurance);
    const auto start = Clock::now();
    scene_ = std::make_unique<RayScene>(in_.device, still_);
    lights_ = std::make_unique<LightSet>(*scene_);
    // Objects and lights are still: one ambient term (light shooting included) for the whole
    // animation, resolved as render_image resolves it, with the animation's seed.
    inputs_.emplace(resolve_integrator_inputs(*scene_, *lights_, in_.render, in_.obscurance, setup_));
    setup_seconds_ = seconds_since(start);
    pixels_ = size_t(in_.render.width) * in_.render.height;
  }

  FrameRender render(int frame, Progress* progress) override {
    if (frame < in_.first_frame || frame > in_.last_frame || frame <= last_asked_)
      throw InputError("", "--frame",
                       "frame " + std::to_string(frame) + " is not after the last frame asked, inside " +
                           std::to_string(in_.first_frame) + " to " + std::to_string(in_.last_frame));
    last_asked_ = frame;
    // Frames before this one are done or skipped: nothing reads their buffers again.
    while (!buffers_.empty() && buffers_.begin()->first < frame) release(buffers_.begin());
    peak_bytes_ = current_bytes();
    const int n = int(in_.reuse_frames);
    const int lo = std::max(in_.first_frame, frame - n), hi = std::min(in_.last_frame, frame + n);
    const int from = std::max(lo, traced_up_to_ + 1);
    if (progress) {
      progress->done = 0;
      progress->total = uint64_t(pixels_) * uint64_t(std::max(0, hi - from + 1));
    }
    // Frames before `frame` traced now (after a restart) are paid for by this one.
    RayCounts extra_rays;
    uint64_t extra_dropped = 0;
    double extra_seconds = 0;
    for (int g = from; g <= hi; ++g) {
      const auto traced = Clock::now();
      RayCounts rays;
      uint64_t dropped = 0;
      trace_frame(g, frame, progress, rays, dropped);
      traced_up_to_ = g;
      if (g >= frame) {
        FrameBuffers& b = buffers(g);
        b.rays = rays;
        b.dropped = dropped;
        b.seconds = seconds_since(traced);
      } else {
        extra_rays += rays;
        extra_dropped += dropped;
        extra_seconds += seconds_since(traced);
      }
    }
    const auto finishing = Clock::now();
    FrameRender out;
    out.result = finish(frame, out.reuse);
    const FrameBuffers& own = buffers(frame);
    out.result.rays = own.rays;
    out.result.rays += extra_rays;
    out.result.dropped_samples = own.dropped + extra_dropped;
    out.result.seconds = own.seconds + extra_seconds + seconds_since(finishing) + setup_seconds_;
    out.result.ambient_seconds = setup_seconds_;
    setup_seconds_ = 0;  // the shared setup (scene, ambient term) is paid once, by the first frame made
    out.reuse.peak_cache_bytes = peak_bytes_;
    release(buffers_.find(frame));
    return out;
  }

 private:
  size_t channels() const { return aovs_.size() * 3; }
  size_t current_bytes() const {
    size_t b = spare_ ? spare_->bytes() : 0;
    for (const auto& [f, buf] : buffers_) b += buf->bytes();
    return b;
  }
  FrameBuffers& buffers(int frame) {
    auto it = buffers_.find(frame);
    if (it == buffers_.end()) {
      std::unique_ptr<FrameBuffers> b;
      if (spare_) {
        b = std::move(spare_);
        b->clear();
      } else {
        b = std::make_unique<FrameBuffers>(pixels_, channels());
      }
      it = buffers_.emplace(frame, std::move(b)).first;
      peak_bytes_ = std::max(peak_bytes_, current_bytes());
    }
    return *it->second;
  }
  // A finished frame's buffers are kept for the next frame of the group: zeroing them again is
  // cheaper than fresh pages (a frame at 400 x 300 is 27 MB).
  void release(std::map<int, std::unique_ptr<FrameBuffers>>::iterator it) {
    spare_ = std::move(it->second);
    buffers_.erase(it);
  }
  Camera camera(int frame) {
    auto it = cameras_.find(frame);
    if (it != cameras_.end()) return it->second;
    // The camera alone, not a posed copy of the whole scene.
    const Camera c = in_.scene.animation ? camera_at_frame(in_.scene, frame).value_or(in_.rest_camera)
                                         : in_.scene.camera.value_or(in_.rest_camera);
    if (cameras_.size() > 4 * in_.reuse_frames + 4)
      cameras_.erase(cameras_.begin());  // only the group's are asked again
    return cameras_.emplace(frame, c).first->second;
  }

  // Traces frame g's native samples into its own buffers (when g >= the frame being asked) and
  // reprojects its diffuse first hits into the buffers of the pending frames of its group.
  void trace_frame(int g, int asked, Progress* progress, RayCounts& total_rays, uint64_t& total_dropped) {
    const RenderSettings& base = in_.render;
    RenderSettings render = base;
    render.seed = frame_seed(base.seed, g);
    IntegratorInputs inputs = *inputs_;
    inputs.render = render;
    const ObscuranceIntegrator integrator(inputs);
    const auto pixel_sampler = make_sampler(render.sampler, render.spp, render.seed);
    const PinholeCamera pinhole(camera(g), render.width, render.height);
    FrameBuffers* own = g >= asked ? &buffers(g) : nullptr;
    // The other eyes of g's group that are still to be made.
    const int n = int(in_.reuse_frames);
    std::vector<CameraProjection> eyes;
    std::vector<FrameBuffers*> targets;
    for (int h = std::max(asked, g - n); h <= std::min(in_.last_frame, g + n); ++h) {
      if (h == g) continue;
      eyes.emplace_back(camera(h), render.width, render.height);
      targets.push_back(&buffers(h));
    }

    const size_t aov_count = aovs_.size(), ch = channels();
    const uint32_t tiles_x = (render.width + kTileSize - 1) / kTileSize;
    const uint32_t tiles_y = (render.height + kTileSize - 1) / kTileSize;
    std::mutex merge;
    auto add = [ch](FrameBuffers& to, uint64_t p, const int64_t* f) {
      std::atomic<int64_t>* s = &to.diffuse[p * ch];
      for (size_t c = 0; c < ch; ++c)
        if (f[c]) s[c].fetch_add(f[c], std::memory_order_relaxed);
    };
    auto render_tile = [&](uint32_t tile) {
      if (progress && progress->cancel.load(std::memory_order_relaxed)) return;
      const uint32_t x0 = (tile % tiles_x) * kTileSize, y0 = (tile / tiles_x) * kTileSize;
      const uint32_t x1 = std::min(x0 + kTileSize, render.width), y1 = std::min(y0 + kTileSize, render.height);
      const uint32_t tile_width = x1 - x0, tile_pixels = tile_width * (y1 - y0);
      RayCounts rays;
      uint64_t dropped = 0;
      std::vector<CameraSample> batch;
      std::vector<Rgb> value;
      std::vector<int64_t> fixed;  // per sample x channel
      RayStream first_hits;
      OcclusionStream visibility;
      std::vector<uint32_t> landing;  // per reprojection ray (its tag): sample x eyes + eye, then the target pixel
      auto flush = [&] {
        value.assign(batch.size() * aov_count, Rgb(0.0f));
        integrator.trace_many(batch.data(), batch.size(), value.data(), rays);
        // The first hits again (the integrator keeps them to itself), the batch's camera rays as
        // one coherent stream: which surface each sample saw, and from where.
        first_hits.clear();
        for (const CameraSample& cs : batch) first_hits.push(cs.ray);
        scene_->intersect(first_hits, true);
        rays.camera += batch.size();
        fixed.assign(batch.size() * ch, 0);
        visibility.clear();
        landing.clear();
        for (size_t i = 0; i < batch.size(); ++i) {
          const Rgb* v = &value[i * aov_count];
          bool finite = true;
          for (size_t a = 0; a < aov_count; ++a)
            finite = finite && v[a].is_finite() &&
                     std::max({std::abs(v[a].r), std::abs(v[a].g), std::abs(v[a].b)}) < kMaxSampleValue;
          if (!finite) {
            ++dropped;
            continue;
          }
          const uint64_t pixel = batch[i].pixel;
          Hit hit;
          std::optional<SurfacePoint> sp;
          if (first_hits.hit(i, &hit)) {
            sp = scene_->surface(batch[i].ray, hit);
            if (!reusable(scene_->material(sp->material))) sp.reset();
          }
          if (!sp) {
            if (own) {
              float* s = &own->other[pixel * ch];
              for (size_t a = 0; a < aov_count; ++a) {
                s[3 * a] += v[a].r;
                s[3 * a + 1] += v[a].g;
                s[3 * a + 2] += v[a].b;
              }
              ++own->native_other[pixel];
            }
            continue;
          }
          int64_t* f = &fixed[i * ch];
          for (size_t a = 0; a < aov_count; ++a) {
            f[3 * a] = std::llround(double(v[a].r) * kFixedScale);
            f[3 * a + 1] = std::llround(double(v[a].g) * kFixedScale);
            f[3 * a + 2] = std::llround(double(v[a].b) * kFixedScale);
          }
          if (own) {
            add(*own, pixel, f);
            ++own->native_diffuse[pixel];
          }
          for (size_t t = 0; t < eyes.size(); ++t) {
            const std::optional<uint32_t> to = facing_pixel(eyes[t], sp->position, sp->geometric_normal);
            if (!to) continue;
            visibility.push(eye_ray(sp->position, sp->geometric_normal, eyes[t].eye()), uint32_t(landing.size() / 2));
            landing.push_back(uint32_t(i * eyes.size() + t));
            landing.push_back(*to);
          }
        }
        // Reprojection rays towards one eye from neighbouring pixels' hits: Embree packets.
        if (visibility.size()) {
          scene_->occluded(visibility);
          rays.reprojection += visibility.size();
          visibility.for_each([&](uint32_t tag, bool occluded) {
            if (occluded) return;
            const uint32_t which = landing[2 * tag], to = landing[2 * tag + 1];
            FrameBuffers& target = *targets[which % eyes.size()];
            add(target, to, &fixed[(which / eyes.size()) * ch]);
            target.reused[to].fetch_add(1, std::memory_order_relaxed);
          });
        }
        batch.clear();
      };
      std::vector<Vec2> jitter(render.spp);
      for (uint32_t local = 0; local < tile_pixels; ++local) {
        const uint32_t x = x0 + local % tile_width, y = y0 + local / tile_width;
        const uint64_t pixel = uint64_t(y) * render.width + x;
        pixel_sampler->get_2d_set(pixel, Dim::PixelFilter, jitter.data());
        for (uint32_t s = 0; s < render.spp; ++s) {
          batch.push_back({pinhole.generate(x + jitter[s].x, y + jitter[s].y), pixel, s});
          if (batch.size() == kBatchSamples) {
            if (progress && progress->cancel.load(std::memory_order_relaxed)) return;
            flush();
          }
        }
      }
      if (progress && progress->cancel.load(std::memory_order_relaxed)) return;
      if (!batch.empty()) flush();
      if (progress) {
        progress->done += tile_pixels;
        progress->rays += rays.total();
      }
      std::lock_guard<std::mutex> lock(merge);
      total_rays += rays;
      total_dropped += dropped;
    };
    tbb::task_arena arena(base.threads > 0 ? static_cast<int>(base.threads) : tbb::task_arena::automatic);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<uint32_t>(0, tiles_x * tiles_y, 1),
                        [&](const tbb::blocked_range<uint32_t>& r) {
                          for (uint32_t t = r.begin(); t != r.end(); ++t) render_tile(t);
                        });
    });
    if (progress && progress->cancel) {
      // Half-splatted buffers: start the group again on the next call.
      buffers_.clear();
      traced_up_to_ = INT_MIN;
      last_asked_ = INT_MIN;
      throw Cancelled();
    }
  }

  // The image of a frame whose group is complete, and its reuse statistics.
  RenderResult finish(int frame, FrameReuseStats& stats) {
    const FrameBuffers& b = buffers(frame);
    RenderResult result;
    result.image = Image(int(in_.render.width), int(in_.render.height));
    for (const std::string& name : aovs_) result.image.add_layer(name);
    result.average_reflectivity = setup_.average_reflectivity;
    result.ambient_intensity = setup_.ambient_intensity;
    result.ambient_source = setup_.ambient_source;
    result.lightshot = setup_.lightshot;
    result.ambient_field = setup_.ambient_field;
    // Bins 0 .. twice what a still camera reuses (2n x spp), the last one "or more".
    const uint64_t last_bin = 4 * uint64_t(in_.reuse_frames) * in_.render.spp;
    stats.reused_per_pixel_histogram.assign(last_bin + 1, 0);
    const size_t aov_count = aovs_.size(), ch = channels();
    for (size_t p = 0; p < pixels_; ++p) {
      const uint32_t native = b.native_other[p] + b.native_diffuse[p];
      stats.native_samples += native;
      // Reused samples count only where the native samples found diffuse surface.
      const uint32_t reused = b.native_diffuse[p] ? b.reused[p].load() : 0;
      stats.reused_samples += reused;
      ++stats.reused_per_pixel_histogram[std::min<uint64_t>(reused, last_bin)];
      if (native == 0) continue;
      const double inv_native = 1.0 / native;
      const double diffuse_weight =
          b.native_diffuse[p] ? inv_native * b.native_diffuse[p] / (double(b.native_diffuse[p] + reused) * kFixedScale)
                              : 0;
      const uint32_t x = uint32_t(p % in_.render.width), y = uint32_t(p / in_.render.width);
      for (size_t a = 0; a < aov_count; ++a) {
        float c[3];
        for (int k = 0; k < 3; ++k)
          c[k] = float(b.other[p * ch + 3 * a + k] * inv_native +
                       double(b.diffuse[p * ch + 3 * a + k].load()) * diffuse_weight);
        result.image.at(int(a), x, y) = Rgb(c[0], c[1], c[2]);
      }
    }
    return result;
  }

  FrameRendererInputs in_;
  Scene still_;  // the scene at any frame: nothing but the camera moves
  std::vector<std::string> aovs_;
  std::unique_ptr<RayScene> scene_;
  std::unique_ptr<LightSet> lights_;
  RenderResult setup_;                      // the ambient term, light shooting and its tallies
  std::optional<IntegratorInputs> inputs_;  // resolved once; per frame only the seed changes
  double setup_seconds_ = 0;
  size_t pixels_ = 0;
  std::map<int, Camera> cameras_;  // of recent frames
  std::map<int, std::unique_ptr<FrameBuffers>> buffers_;
  std::unique_ptr<FrameBuffers>
      spare_;  // the last released frame's, for the next one  // the frames of the active group still to be made
  int traced_up_to_ = INT_MIN;  // frames up to this one have been traced
  int last_asked_ = INT_MIN;
  size_t peak_bytes_ = 0;  // of buffers_, since the frame being made was asked
};

}  // namespace

std::optional<std::string> camera_obscurance_reuse_refusal(const FrameRendererInputs& in) {
  if (in.render.integrator != "obscurance")
    return "it reuses obscurances: the " + in.render.integrator + " integrator has none (use --reuse none)";
  if (in.obscurance.sparse)
    return std::string(
        "--sparse interpolates W between pixels of one eye, which camera reuse does not carry to the "
        "other eyes: drop --sparse, or use --reuse none");
  if (!in.scene.animation) return std::string("the scene has no animation");
  const Animation& a = *in.scene.animation;
  for (size_t i = 0; i < in.scene.objects.size(); ++i)
    if (a.moves(i))
      return "object '" + in.scene.objects[i].name +
             "' moves, and a reprojected hit holds only while the geometry is still (use --reuse none)";
  if (!a.point_lights.empty() || !a.directional_lights.empty() || !a.emissions.empty())
    return std::string(
        "the camera and lights both move: reprojected direct light holds only for still lights "
        "(use --reuse none)");
  return std::nullopt;
}

std::unique_ptr<FrameRenderer> make_camera_obscurance_reuse(const FrameRendererInputs& in) {
  if (auto why = camera_obscurance_reuse_refusal(in)) throw InputError("", "--reuse", "obscurance: " + *why);
  return std::make_unique<CameraObscuranceReuse>(in);
}

}  // namespace obscura
