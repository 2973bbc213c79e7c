#include "render/ao_integrator.h"

#include <vector>

#include "accel/ray_stream.h"
#include "core/frame.h"
#include "sampling/hash.h"
#include "sampling/cosine_directions.h"

namespace obscura {

AoIntegrator::AoIntegrator(const IntegratorInputs& inputs)
    : in_(inputs),
      sampler_(make_sampler(inputs.render.sampler, inputs.obscurance.rays, mix64(inputs.render.seed + 1))),
      max_distance_(inputs.render.ao_distance > 0 ? inputs.render.ao_distance : inputs.dmax) {}

void AoIntegrator::trace(const Ray& camera_ray, uint64_t pixel, uint32_t sample, Rgb* aovs, RayCounts& counts) const {
  const CameraSample cs{camera_ray, pixel, sample};
  trace_many(&cs, 1, aovs, counts);
}

void AoIntegrator::trace_many(const CameraSample* samples, size_t count, Rgb* aovs, RayCounts& counts) const {
  // One per thread, kept warm: a batch allocates nothing once its vectors have grown.
  struct Scratch {
    RayStream camera;
    OcclusionStream ao;
    std::vector<Vec2> u;
    std::vector<float> dx, dy, dz;
    std::vector<uint32_t> slots;  // per sample that hits: its AO rays' slots in the stream
    std::vector<uint8_t> hit;     // per sample: whether its camera ray hit (and so has AO rays)
  };
  thread_local Scratch s;
  const RayScene& scene = in_.scene;
  s.camera.clear();
  for (size_t i = 0; i < count; ++i) s.camera.push(samples[i].ray);
  scene.intersect(s.camera, /*coherent=*/true);
  counts.camera += count;

  const uint32_t n = sampler_->count();
  s.u.resize(n);
  s.dx.resize(n), s.dy.resize(n), s.dz.resize(n);
  s.slots.resize(count * n);
  s.hit.resize(count);
  OcclusionStream& ao = s.ao;
  ao.clear();
  for (size_t i = 0; i < count; ++i) {
    Hit hit;
    s.hit[i] = s.camera.hit(i, &hit);
    if (!s.hit[i]) continue;
    // surface() already turns both normals towards the viewer, as pbrt's FaceForward does.
    const SurfacePoint sp = scene.surface(samples[i].ray, hit);
    // AO counts open rays: their order is free, so the sampler may skip its index permutation.
    sampler_->get_2d_unordered_set(hash_combine(samples[i].pixel, samples[i].sample), Dim::Obscurance, s.u.data());
    cosine_directions(Frame(sp.shading_normal), s.u.data(), n, s.dx.data(), s.dy.data(), s.dz.data());
    // spawn_ray's two origins, off the side of the geometric normal each direction leaves by.
    const Vec3 ng = sp.geometric_normal;
    ao.push_from_point(offset_origin(sp.position, ng), offset_origin(sp.position, -ng), ng, s.dx.data(), s.dy.data(),
                       s.dz.data(), n, max_distance_, static_cast<uint32_t>(i), &s.slots[i * n]);
  }
  scene.occluded(ao);
  counts.obscurance += ao.size();
  // With cosine sampling pbrt's weight cos / (pi pdf) is exactly 1 per unoccluded ray (and a
  // sample that hits nothing adds 0).
  for (size_t i = 0; i < count; ++i) {
    if (!s.hit[i]) continue;
    const uint32_t* slots = &s.slots[i * n];
    uint32_t open = 0;
    for (uint32_t k = 0; k < n; ++k) open += !ao.occluded(slots[k]);
    aovs[i] += Rgb(static_cast<float>(open) / n);
  }
}

}  // namespace obscura
