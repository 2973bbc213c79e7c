#include "render/ao_integrator.h"

#include "core/frame.h"
#include "sampling/hash.h"
#include "sampling/warp.h"

namespace obscura {

AoIntegrator::AoIntegrator(const IntegratorInputs& inputs)
    : in_(inputs),
      sampler_(make_sampler(inputs.render.sampler, inputs.obscurance.rays, mix64(inputs.render.seed + 1))),
      max_distance_(inputs.render.ao_distance > 0 ? inputs.render.ao_distance : inputs.dmax) {}

void AoIntegrator::trace(const Ray& camera_ray, uint64_t pixel, uint32_t sample, Rgb* aovs, RayCounts& counts) const {
  ++counts.camera;
  Hit hit;
  if (!in_.scene.intersect(camera_ray, &hit)) return;
  // surface() already turns both normals towards the viewer, as pbrt's FaceForward does.
  const SurfacePoint sp = in_.scene.surface(camera_ray, hit);
  const Frame frame(sp.shading_normal);
  const uint64_t element = hash_combine(pixel, sample);
  const uint32_t n = sampler_->count();
  uint32_t open = 0;
  for (uint32_t i = 0; i < n; ++i) {
    const Vec3 dir = frame.to_world(cosine_hemisphere(sampler_->get_2d(element, i, Dim::Obscurance)));
    // With cosine sampling pbrt's weight cos / (pi pdf) is exactly 1 per unoccluded ray.
    ++counts.obscurance;
    if (!in_.scene.occluded(spawn_ray(sp.position, sp.geometric_normal, dir, max_distance_))) ++open;
  }
  aovs[0] += Rgb(static_cast<float>(open) / n);
}

}  // namespace obscura
