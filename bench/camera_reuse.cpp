// Camera animation with obscurance reuse (issue 13 item 3, dissertation 7.2) against independent
// frames: time, RMSE against converged independent frames, and flicker.
//
//   obscura_camera_reuse [--scene bench/scenes/living_room.json] [--frames 48] [--width 400]
//       [--height 300] [--n 3[,4..]] [--spp 1] [--independent-spp 1,2,4,8] [--reference-spp 64]
//       [--threads T] [--png out.png]
//
// The camera pans and dollies across the room (about a pixel per frame), objects and lights still.
// Every method renders every frame. Reference frames (three consecutive pairs, at --reference-spp,
// as two halves of independent seeds) are converged independent renders of the same eyes; the
// halves' difference gives the reference's own variance, which is subtracted from each MSE.
// Flicker is the RMSE of the change of the error between consecutive frames, (x_f - ref_f) -
// (x_f+1 - ref_f+1), the true change the motion causes taken out by the references: at the same
// pixel ("screen"), and following the surface ("surface": pixel p of frame f against the pixel of
// f+1 that p's centre hit reprojects to, where visible), the noise that crawls or boils on a wall. Independent frames
// use a seed per frame, like the reused frames' native samples; their time includes the light shooting of the ambient
// term, which `render` does per frame (the BVH is built once for both methods). "Equal RMSE" interpolates the
// independent runs' time (linear in spp) at the spp where their RMSE (log-log in spp) equals the reuse run's. Validates
// as it times: every reused frame must have reused samples, or it exits with status 1.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "image/image_io.h"
#include "render/camera_obscurance_reuse.h"
#include "render/primary_hits.h"
#include "render/render_job.h"
#include "render/reprojection.h"
#include "sampling/hash.h"
#include "scene/scene_at_frame.h"
#include "scene/scene_loader.h"

using namespace obscura;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Options {
  std::string scene = "bench/scenes/living_room.json";
  int frames = 48;
  uint32_t width = 400, height = 300, spp = 1, reference_spp = 64, threads = 0;
  std::vector<uint32_t> independent_spp = {1, 2, 4, 8};
  std::vector<uint32_t> n = {3};  // --reuse-frames values, one reuse run each
  std::string png;
  bool time_only = false;  // --time-only: the reuse runs' time, no references or independent frames
};

std::vector<uint32_t> parse_list(const char* s) {
  std::vector<uint32_t> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(uint32_t(std::stoul(item)));
  return out;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "obscura_camera_reuse: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--scene")
      o.scene = value();
    else if (a == "--frames")
      o.frames = std::atoi(value());
    else if (a == "--width")
      o.width = uint32_t(std::atoi(value()));
    else if (a == "--height")
      o.height = uint32_t(std::atoi(value()));
    else if (a == "--n")
      o.n = parse_list(value());
    else if (a == "--spp")
      o.spp = uint32_t(std::atoi(value()));
    else if (a == "--independent-spp")
      o.independent_spp = parse_list(value());
    else if (a == "--reference-spp")
      o.reference_spp = uint32_t(std::atoi(value()));
    else if (a == "--threads")
      o.threads = uint32_t(std::atoi(value()));
    else if (a == "--png")
      o.png = value();
    else if (a == "--time-only")
      o.time_only = true;
    else {
      std::fprintf(stderr, "obscura_camera_reuse: unknown option %s\n", a.c_str());
      std::exit(2);
    }
  }
  if (o.frames < 8) {
    std::fprintf(stderr, "obscura_camera_reuse: --frames must be at least 8\n");
    std::exit(2);
  }
  return o;
}

// The scene's camera moved by `move` and its target by `turn` over the frames, linearly.
void add_camera_path(Scene& s, int frames, Vec3 move, Vec3 turn) {
  Animation a;
  a.first_frame = 0;
  a.last_frame = frames - 1;
  const Camera c = *s.camera;
  a.camera.position.times = {0.0, double(frames - 1)};
  a.camera.position.values = {c.position, c.position + move};
  a.camera.look_at.times = {0.0, double(frames - 1)};
  a.camera.look_at.values = {c.look_at, c.look_at + turn};
  s.animation = a;
}

struct Reference {
  int frame;
  ImageLayer mean;
  double own_variance;              // mean over pixels and channels of the reference's variance
  std::vector<int64_t> next_pixel;  // per pixel: where its centre hit lands in frame + 1, or -1
};

double mse(const ImageLayer& a, const ImageLayer& b) {
  double s = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    const Rgb d = a.pixels[i] - b.pixels[i];
    s += (double(d.r) * d.r + double(d.g) * d.g + double(d.b) * d.b) / 3;
  }
  return s / a.pixels.size();
}

struct Score {
  double seconds = 0, rmse = 0, flicker = 0, surface_flicker = 0;
};

double sq(Rgb d) { return (double(d.r) * d.r + double(d.g) * d.g + double(d.b) * d.b) / 3; }

// `frames`: the final layer of every frame.
Score score(const std::vector<ImageLayer>& frames, const std::vector<Reference>& refs, double seconds) {
  Score s;
  s.seconds = seconds;
  double m = 0;
  for (const Reference& r : refs) m += std::max(0.0, mse(frames[r.frame], r.mean) - r.own_variance);
  s.rmse = std::sqrt(m / refs.size());
  double f = 0, g = 0;
  int pairs = 0;
  for (size_t i = 0; i + 1 < refs.size(); i += 2) {
    const Reference &ra = refs[i], &rb = refs[i + 1];
    const ImageLayer& a = frames[ra.frame];
    const ImageLayer& b = frames[rb.frame];
    double same = 0, along = 0;
    size_t followed = 0;
    for (size_t p = 0; p < a.pixels.size(); ++p) {
      const Rgb ea = a.pixels[p] - ra.mean.pixels[p];
      same += sq(ea - (b.pixels[p] - rb.mean.pixels[p]));
      if (const int64_t q = ra.next_pixel[p]; q >= 0) {
        along += sq(ea - (b.pixels[q] - rb.mean.pixels[q]));
        ++followed;
      }
    }
    // Both references' noise enters the change too.
    f += std::max(0.0, same / a.pixels.size() - ra.own_variance - rb.own_variance);
    g += std::max(0.0, along / std::max<size_t>(1, followed) - ra.own_variance - rb.own_variance);
    ++pairs;
  }
  s.flicker = std::sqrt(f / pairs);
  s.surface_flicker = std::sqrt(g / pairs);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  Scene scene = load_scene(o.scene);
  ObscuranceSettings obscurance;
  if (scene.settings.contains("obscurance"))
    read_settings(scene.settings["obscurance"], "/obscurance", scene.source, obscurance);
  if (!scene.camera) {
    std::fprintf(stderr, "obscura_camera_reuse: %s has no camera\n", o.scene.c_str());
    return 2;
  }
  add_camera_path(scene, o.frames, {-1.0f, 0.0f, -0.5f}, {-0.5f, 0.0f, 0.0f});
  RenderSettings render;
  render.width = o.width;
  render.height = o.height;
  render.threads = o.threads;
  render.seed = 1;
  EmbreeDevice device(o.threads);
  const Scene still = scene_at_frame(scene, 0);
  const RayScene rays(device, still);
  std::vector<Camera> cameras;
  for (int f = 0; f < o.frames; ++f) cameras.push_back(*scene_at_frame(scene, f).camera);
  std::printf("scene %s, %d frames %ux%u, obscurance rays %u, dmax %s, ambient %s, threads %u\n", o.scene.c_str(),
              o.frames, o.width, o.height, obscurance.rays,
              obscurance.dmax ? std::to_string(*obscurance.dmax).c_str() : "default", obscurance.ambient.c_str(),
              o.threads);

  // References: three consecutive pairs spread over the animation.
  std::vector<Reference> refs;
  const auto ref_start = Clock::now();
  for (int base : {o.frames / 4, o.frames / 2, 3 * o.frames / 4}) {
    if (o.time_only) break;
    for (int f : {base, base + 1}) {
      RenderSettings r = render;
      r.spp = std::max(1u, o.reference_spp / 2);
      r.seed = hash_combine(777, f);
      const RenderResult a = render_image(rays, cameras[f], r, obscurance, nullptr);
      r.seed = hash_combine(778, f);
      const RenderResult b = render_image(rays, cameras[f], r, obscurance, nullptr);
      Reference ref{f, a.image.layers[0], 0, {}};
      if (f == base) {
        const std::vector<PrimaryHit> hits = primary_hits(rays, cameras[f], o.width, o.height);
        const CameraProjection next(cameras[f + 1], o.width, o.height);
        ref.next_pixel.assign(hits.size(), -1);
        for (size_t p = 0; p < hits.size(); ++p) {
          uint64_t traced = 0;
          if (!hits[p].valid) continue;
          if (auto q = reproject(rays, next, hits[p].p, hits[p].ng, traced)) ref.next_pixel[p] = *q;
        }
      }
      for (size_t p = 0; p < ref.mean.pixels.size(); ++p)
        ref.mean.pixels[p] = (a.image.layers[0].pixels[p] + b.image.layers[0].pixels[p]) * 0.5f;
      ref.own_variance = mse(a.image.layers[0], b.image.layers[0]) / 4;  // Var((A+B)/2) = E(A-B)^2 / 4
      refs.push_back(std::move(ref));
    }
  }
  std::printf("references: %zu frames at %u spp in %.1f s\n", refs.size(), o.reference_spp, since(ref_start));

  // Reuse, one run per n.
  std::vector<Score> reuse_scores;
  std::vector<std::vector<ImageLayer>> reuse_frames;
  for (uint32_t n : o.n) {
    std::vector<ImageLayer> reused;
    uint64_t native = 0, reused_samples = 0, rays_total = 0, reprojection_rays = 0;
    size_t peak = 0;
    RenderSettings r = render;
    r.spp = o.spp;
    const auto start = Clock::now();
    auto frames = make_camera_obscurance_reuse(
        FrameRendererInputs{device, scene, *scene.camera, r, obscurance, n, 0, o.frames - 1});
    for (int f = 0; f < o.frames; ++f) {
      FrameRender fr = frames->render(f, nullptr);
      if (fr.reuse.reused_samples == 0) {
        std::fprintf(stderr, "obscura_camera_reuse: frame %d reused no samples\n", f);
        return 1;
      }
      native += fr.reuse.native_samples;
      reused_samples += fr.reuse.reused_samples;
      rays_total += fr.result.rays.total();
      reprojection_rays += fr.result.rays.reprojection;
      peak = std::max(peak, fr.reuse.peak_cache_bytes);
      reused.push_back(std::move(fr.result.image.layers[0]));
    }
    if (o.time_only) {
      std::printf("reuse n=%u spp=%u: %.2f s (%.3f s/frame), rays %.1fM (reprojection %.1fM)\n", n, o.spp, since(start),
                  since(start) / o.frames, rays_total * 1e-6, reprojection_rays * 1e-6);
      continue;
    }
    const Score reuse = score(reused, refs, since(start));
    std::printf(
        "reuse n=%u spp=%u: %.1f s (%.3f s/frame), RMSE %.5f, flicker screen %.5f surface %.5f, reused/native "
        "%.2f, rays %.1fM (reprojection %.1fM), peak cache %.1f MB\n",
        n, o.spp, reuse.seconds, reuse.seconds / o.frames, reuse.rmse, reuse.flicker, reuse.surface_flicker,
        double(reused_samples) / native, rays_total * 1e-6, reprojection_rays * 1e-6, peak / 1048576.0);
    reuse_scores.push_back(reuse);
    reuse_frames.push_back(std::move(reused));
  }

  if (o.time_only) return 0;

  // Independent frames.
  std::vector<Score> independent;
  std::vector<std::vector<ImageLayer>> independent_frames;
  for (uint32_t spp : o.independent_spp) {
    RenderSettings r = render;
    r.spp = spp;
    std::vector<ImageLayer> frames;
    const auto start = Clock::now();
    for (int f = 0; f < o.frames; ++f) {
      r.seed = hash_combine(render.seed, uint64_t(f));
      frames.push_back(std::move(render_image(rays, cameras[f], r, obscurance, nullptr).image.layers[0]));
    }
    independent.push_back(score(frames, refs, since(start)));
    const Score& s = independent.back();
    std::printf("independent spp=%u: %.1f s (%.3f s/frame), RMSE %.5f, flicker screen %.5f surface %.5f\n", spp,
                s.seconds, s.seconds / o.frames, s.rmse, s.flicker, s.surface_flicker);
    independent_frames.push_back(std::move(frames));
  }

  // Equal RMSE: the independent spp whose RMSE is the reuse run's (log-log between neighbours).
  for (size_t k = 0; k < o.n.size(); ++k) {
    const Score& reuse = reuse_scores[k];
    std::printf("n=%u: ", o.n[k]);
    double equal_spp = -1, equal_seconds = -1, equal_flicker = -1, equal_surface_flicker = -1;
    for (size_t i = 0; i + 1 < independent.size(); ++i) {
      const Score &a = independent[i], &b = independent[i + 1];
      if (!(reuse.rmse <= a.rmse && reuse.rmse >= b.rmse)) continue;
      const double la = std::log(double(o.independent_spp[i])), lb = std::log(double(o.independent_spp[i + 1]));
      const double t = (std::log(reuse.rmse) - std::log(a.rmse)) / (std::log(b.rmse) - std::log(a.rmse));
      equal_spp = std::exp(la + t * (lb - la));
      const double u = (equal_spp - o.independent_spp[i]) / double(o.independent_spp[i + 1] - o.independent_spp[i]);
      equal_seconds = a.seconds + u * (b.seconds - a.seconds);
      equal_flicker = std::exp(std::log(a.flicker) + t * (std::log(b.flicker) - std::log(a.flicker)));
      equal_surface_flicker =
          std::exp(std::log(a.surface_flicker) + t * (std::log(b.surface_flicker) - std::log(a.surface_flicker)));
    }
    if (equal_spp > 0)
      std::printf(
          "equal RMSE: independent at %.2f spp would take %.1f s: reuse is %.2fx faster; flicker screen %.5f "
          "surface %.5f (independent, interpolated) vs screen %.5f surface %.5f (reuse)\n",
          equal_spp, equal_seconds, equal_seconds / reuse.seconds, equal_flicker, equal_surface_flicker, reuse.flicker,
          reuse.surface_flicker);
    else
      std::printf("equal RMSE: outside the independent runs' range (RMSE %.5f .. %.5f); add spp values\n",
                  independent.front().rmse, independent.back().rmse);
  }

  if (!o.png.empty()) {
    const Score& reuse = reuse_scores[0];
    const std::vector<ImageLayer>& reused = reuse_frames[0];
    // One frame side by side: reference | independent at the spp nearest equal time | reuse.
    size_t nearest = 0;
    for (size_t i = 0; i < independent.size(); ++i)
      if (std::abs(independent[i].seconds - reuse.seconds) < std::abs(independent[nearest].seconds - reuse.seconds))
        nearest = i;
    const Reference& ref = refs[2];
    Image side(int(3 * o.width), int(o.height));
    side.add_layer("final");
    for (uint32_t y = 0; y < o.height; ++y)
      for (uint32_t x = 0; x < o.width; ++x) {
        const size_t p = size_t(y) * o.width + x;
        side.at(0, int(x), int(y)) = ref.mean.pixels[p];
        side.at(0, int(o.width + x), int(y)) = independent_frames[nearest][ref.frame].pixels[p];
        side.at(0, int(2 * o.width + x), int(y)) = reused[ref.frame].pixels[p];
      }
    write_png(o.png, side, "final");
    std::printf("wrote %s: frame %d, reference %u spp | independent %u spp (%.1f s) | reuse n=%u %u spp (%.1f s)\n",
                o.png.c_str(), ref.frame, o.reference_spp, o.independent_spp[nearest], independent[nearest].seconds,
                o.n[0], o.spp, reuse.seconds);
  }
  return 0;
}
