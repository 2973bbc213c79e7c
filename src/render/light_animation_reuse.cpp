#include "render/light_animation_reuse.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>

#include "accel/ray_scene.h"
#include "core/error.h"
#include "render/image_tiles.h"
#include "render/light_set.h"
#include "render/obscurance_integrator.h"
#include "scene/scene_at_frame.h"

namespace obscura {

namespace {

// Recordings larger than half the machine's memory are refused before they are made whole.
size_t recording_budget() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? size_t(pages) * size_t(page) / 2 : size_t(8) << 30;
}

bool same_bits(Rgb a, Rgb b) { return std::memcmp(&a, &b, sizeof a) == 0; }

class LightAnimationReuse final : public FrameRenderer {
 public:
  explicit LightAnimationReuse(const FrameRendererInputs& in)
      : in_(in),
        geometry_scene_(scene_at_frame(in.scene, in.first_frame)),
        geometry_(in.device, geometry_scene_),
        geometry_lights_(geometry_),
        camera_(camera_at_frame(geometry_scene_, in.rest_camera)),
        tiles_(camera_, in.render) {
    validate(in.render);
    validate(in.obscurance);
  }

  FrameRender render(int frame, Progress* progress) override {
    const auto start = std::chrono::steady_clock::now();
    const Scene posed = scene_at_frame(in_.scene, frame);
    const RayScene lit(geometry_, posed);
    const LightSet lights(lit);
    FrameRender out;
    RenderResult& result = out.result;
    const IntegratorInputs lighting = resolve_integrator_inputs(lit, lights, in_.render, in_.obscurance, result);
    // W depends on the lights only through the Rave that colour bleeding gives to rays that
    // escape (in an animation the analytic one, which lights do not change): a frame where it
    // differs records its own paths.
    const bool recorded_here =
        !recording_ || (in_.obscurance.color_bleeding && !same_bits(*recorded_rave_, lighting.w_open_reflectivity()));
    if (recorded_here) record(lighting, progress, result.rays);

    const uint64_t samples = uint64_t(in_.render.width) * in_.render.height * in_.render.spp;
    result.image = Image(static_cast<int>(in_.render.width), static_cast<int>(in_.render.height));
    const std::vector<std::string> aovs = ObscuranceIntegrator::aovs();
    for (const std::string& name : aovs) result.image.add_layer(name);
    if (progress) progress->done = 0;
    result.rays += tiles_.render(
        result.image, aovs.size(), progress,
        [&](uint32_t tile, size_t first, const CameraSample* s, size_t count, Rgb* values, RayCounts& rays) {
          recording_->shade_many(s, count, recorded_[tile], first, lighting, values, rays, memo_[tile].data());
        },
        &result.dropped_samples, /*rays=*/false);
    if (progress && progress->cancel) throw Cancelled();
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out.reuse.native_samples = recorded_here ? samples : 0;
    out.reuse.reused_samples = recorded_here ? 0 : samples;
    out.reuse.reused_per_pixel_histogram =
        uniform_reuse_histogram(uint64_t(in_.render.width) * in_.render.height, recorded_here ? 0 : in_.render.spp);
    out.reuse.peak_cache_bytes = recorded_bytes_;
    return out;
  }

 private:
  // Every tile's paths and W, traced with the recording geometry and the frame's Rave (what W
  // reads of the lights); throws Cancelled with nothing kept.
  void record(const IntegratorInputs& lighting, Progress* progress, RayCounts& rays) {
    recording_.reset();
    recorded_.assign(tiles_.count(), RecordedPaths());
    recorded_bytes_ = 0;
    IntegratorInputs inputs{geometry_,
                            geometry_lights_,
                            lighting.render,
                            lighting.obscurance,
                            lighting.dmax,
                            lighting.average_reflectivity,
                            lighting.ambient_intensity};
    inputs.open_reflectivity = lighting.open_reflectivity;
    auto integrator = std::make_unique<ObscuranceIntegrator>(inputs);
    std::mutex merge;
    std::atomic<size_t> bytes{0};
    std::atomic<bool> too_big{false};
    const size_t budget = recording_budget();
    if (progress) {
      progress->done = 0;
      progress->total = uint64_t(in_.render.width) * in_.render.height;
    }
    tiles_.for_each(progress, [&](uint32_t tile) {
      if (too_big) return;
      std::vector<CameraSample> samples;
      tiles_.samples(tile, samples);
      RayCounts tile_rays;
      RecordedPaths& paths = recorded_[tile];
      for (size_t first = 0; first < samples.size(); first += ImageTiles::kBatchSamples) {
        if (progress && progress->cancel.load(std::memory_order_relaxed)) return;
        integrator->record_many(samples.data() + first, std::min(ImageTiles::kBatchSamples, samples.size() - first),
                                paths, tile_rays);
      }
      paths.hits.shrink_to_fit();
      paths.sides.shrink_to_fit();
      paths.first_hit.shrink_to_fit();
      if ((bytes += paths.bytes()) > budget) too_big = true;
      if (progress) {
        progress->done += samples.size() / std::max<uint32_t>(1, in_.render.spp);
        progress->rays += tile_rays.total();
      }
      std::lock_guard<std::mutex> lock(merge);
      rays += tile_rays;
    });
    if (too_big) {
      recorded_.clear();
      throw InputError("", "--reuse",
                       "the light animation's recorded paths outgrow half of this machine's memory (" +
                           std::to_string(budget >> 20) + " MiB) at " + std::to_string(in_.render.width) + "x" +
                           std::to_string(in_.render.height) + " and " + std::to_string(in_.render.spp) +
                           " spp; lower --spp or the resolution, or use --reuse none");
    }
    if (progress && progress->cancel) {
      recorded_.clear();
      throw Cancelled();
    }
    // The shadow rays' answers, remembered from frame to frame: the points do not move, and
    // neither do lights without tracks (or the lamp whose emission alone changes).
    const size_t slots = geometry_lights_.memo_slots();
    memo_.assign(recorded_.size(), {});
    for (size_t t = 0; t < recorded_.size(); ++t) {
      memo_[t].assign(recorded_[t].sides.size() * slots, ShadowMemoSlot{});
      bytes += memo_[t].size() * sizeof(ShadowMemoSlot);
    }
    recorded_bytes_ = bytes;
    recorded_rave_ = lighting.w_open_reflectivity();
    recording_ = std::move(integrator);
  }

  FrameRendererInputs in_;
  Scene geometry_scene_;
  RayScene geometry_;
  LightSet geometry_lights_;  // what the recording integrator is built with; frames bring their own
  Camera camera_;
  ImageTiles tiles_;
  std::unique_ptr<ObscuranceIntegrator> recording_;  // set once recorded_ is complete
  std::vector<RecordedPaths> recorded_;              // per tile
  std::vector<std::vector<ShadowMemoSlot>> memo_;    // per tile, per recorded side
  std::optional<Rgb> recorded_rave_;
  size_t recorded_bytes_ = 0;
};

}  // namespace

std::optional<std::string> light_animation_reuse_refusal(const FrameRendererInputs& in) {
  if (in.render.integrator != "obscurance")
    return "it reuses obscurances: the " + in.render.integrator + " integrator has none (use --reuse none)";
  if (!in.scene.animation) return std::string("the scene has no animation");
  const Animation& a = *in.scene.animation;
  for (size_t o = 0; o < in.scene.objects.size(); ++o)
    if (a.moves(o))
      return "object '" + in.scene.objects[o].name +
             "' moves, and recorded hits hold only while the geometry is still (use --reuse none)";
  if (!a.camera.empty()) return std::string("the camera moves (light-animation reuse needs a still camera)");
  if (in.obscurance.sparse)
    return std::string("--sparse saves obscurance rays per frame, which a light animation traces once anyway: drop "
                       "--sparse, or use --reuse none");
  return std::nullopt;
}

std::unique_ptr<FrameRenderer> make_light_animation_reuse(const FrameRendererInputs& in) {
  if (auto why = light_animation_reuse_refusal(in)) throw InputError("", "--reuse", "obscurance: " + *why);
  return std::make_unique<LightAnimationReuse>(in);
}

}  // namespace obscura
