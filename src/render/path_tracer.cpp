#include "render/path_tracer.h"

#include <algorithm>

#include "core/frame.h"
#include "geometry/lobes.h"
#include "geometry/phong_lobe.h"
#include "sampling/warp.h"

namespace obscura {

namespace {
constexpr float kInvPi = 0.318309886183791f;
enum Aov { kFinal, kDirect, kIndirect };
}  // namespace

PathTracer::PathTracer(const IntegratorInputs& inputs)
    : in_(inputs), sampler_(make_sampler(inputs.render.sampler, inputs.render.spp, inputs.render.seed)) {}

void PathTracer::trace(const Ray& camera_ray, uint64_t pixel, uint32_t sample, Rgb* aovs, RayCounts& counts) const {
  ++counts.camera;
  walk(camera_ray, pixel, sample, 0, true, [&](uint32_t depth, Rgb value) {
    aovs[kFinal] += value;
    aovs[depth <= 1 ? kDirect : kIndirect] += value;
  }, nullptr, counts);
}

void PathTracer::trace_reflected(const Ray& camera_ray, uint64_t pixel, uint32_t sample, Rgb* aovs,
                                 RayCounts& counts) const {
  walk(camera_ray, pixel, sample, 0, false, [&](uint32_t depth, Rgb value) {
    aovs[kFinal] += value;
    aovs[depth <= 1 ? kDirect : kIndirect] += value;
  }, nullptr, counts);
}

PathContinuation PathTracer::continue_path(const Ray& ray, uint64_t pixel, uint32_t sample, RayCounts& counts) const {
  PathContinuation c;
  walk(ray, pixel, sample, 1, true, [&](uint32_t depth, Rgb value) { (depth <= 1 ? c.emitted : c.beyond) += value; },
       &c.emitter_light_pdf, counts);
  return c;
}

template <typename Add>
void PathTracer::walk(Ray ray, uint64_t pixel, uint32_t sample, uint32_t first_depth, bool first_emission,
                      const Add& add, float* first_emitter_pdf, RayCounts& counts) const {
  const RayScene& scene = in_.scene;
  Rgb beta(1.0f);
  bool delta_bounce = true;  // camera rays and mirror/glass bounces cannot be light-sampled
  float bsdf_pdf = 0;        // solid-angle pdf of the last diffuse or glossy bounce, for MIS
  for (uint32_t depth = first_depth; depth < in_.render.max_path_length; ++depth) {
    Hit hit;
    if (!scene.intersect(ray, &hit)) break;
    const SurfacePoint sp = scene.surface(ray, hit);
    const Material& m = scene.material(sp.material);
    if (depth == first_depth && first_emitter_pdf && m.is_emissive() && sp.front_face && in_.lights.has_area_lights()) {
      const float cos_l = std::max(1e-7f, -dot(ray.direction, sp.geometric_normal));
      *first_emitter_pdf = in_.lights.pdf_area(sp.object, sp.triangle) * hit.t * hit.t / cos_l;
    }
    if (m.is_emissive() && sp.front_face && (first_emission || depth != first_depth)) {
      float weight = 1.0f;
      if (!delta_bounce && in_.lights.has_area_lights()) {
        const float cos_l = std::max(1e-7f, -dot(ray.direction, sp.geometric_normal));
        const float light_pdf = in_.lights.pdf_area(sp.object, sp.triangle) * hit.t * hit.t / cos_l;
        weight = power_heuristic(bsdf_pdf, light_pdf);
      }
      add(depth, beta * m.emission * weight);
    }
    if (!m.two_sided && !sp.front_face) break;  // one-sided materials are black from behind
    const uint32_t dim = depth * Dim::kDimsPerBounce;
    // Choose one lobe with probability equal to its fraction; the fraction then cancels.
    const Lobe lobe = choose_lobe(m.lobe_fractions(), sampler_->get_1d(pixel, sample, dim + Dim::LobeChoice));
    const Vec3 wo = -ray.direction;
    Vec3 dir;
    Rgb albedo;
    if (lobe == Lobe::kDiffuse || lobe == Lobe::kTranslucent) {
      const bool transmit = lobe == Lobe::kTranslucent;
      const Rgb tint = m.tint(sp.uv);
      albedo = transmit ? tint * m.transmission_color : tint;
      const Vec3 ng = transmit ? -sp.geometric_normal : sp.geometric_normal;
      const Vec3 ns = transmit ? -sp.shading_normal : sp.shading_normal;
      const Vec2 u_light = sampler_->get_2d(pixel, sample, dim + Dim::LightPoint);
      const float u_select = sampler_->get_1d(pixel, sample, dim + Dim::LightSelect);
      add(depth + 1, beta * in_.lights.direct_lambert(sp.position, ng, ns, albedo, u_select, u_light, true, 1.0f, counts));
      const Vec3 local = cosine_hemisphere(sampler_->get_2d(pixel, sample, dim + Dim::BsdfDirection));
      dir = Frame(ns).to_world(local);
      if (dot(dir, ng) <= 0) break;  // below the true surface: the shading normal lied
      bsdf_pdf = local.z * kInvPi;
      delta_bounce = false;
    } else if (lobe == Lobe::kGlossy) {
      const Vec3 ng = sp.geometric_normal, ns = sp.shading_normal;
      const Vec2 u_light = sampler_->get_2d(pixel, sample, dim + Dim::LightPoint);
      const float u_select = sampler_->get_1d(pixel, sample, dim + Dim::LightSelect);
      add(depth + 1, beta * in_.lights.direct_glossy(sp.position, ng, ns, wo, m.glossy_color, m.glossy_exponent, u_select,
                                                     u_light, true, counts));
      const PhongLobe phong(m.glossy_exponent);
      dir = phong.sample(wo, ns, sampler_->get_2d(pixel, sample, dim + Dim::BsdfDirection));
      if (dot(dir, ns) <= 0 || dot(dir, ng) <= 0) break;  // below the surface: the lobe's absorbed share
      albedo = m.glossy_color * phong.sample_weight(dir, ns);
      bsdf_pdf = phong.pdf(wo, dir, ns);
      delta_bounce = false;
    } else if (lobe == Lobe::kSpecular) {
      albedo = m.specular_color;
      dir = reflect(wo, sp.shading_normal);
      delta_bounce = true;
    } else if (lobe == Lobe::kTransparent) {
      albedo = m.transmission_color;
      dir = sample_dielectric(wo, sp.shading_normal, sp.front_face, m.ior,
                              sampler_->get_1d(pixel, sample, dim + Dim::BsdfDirection))
                .direction;
      delta_bounce = true;
    } else {
      break;  // absorbed
    }
    // Russian roulette by the lobe's albedo keeps the throughput's scale.
    const float survive = std::min(1.0f, albedo.max_component());
    if (survive <= 0 || sampler_->get_1d(pixel, sample, dim + Dim::RussianRoulette) >= survive) break;
    beta *= albedo / survive;
    ray = spawn_ray(sp.position, sp.geometric_normal, dir);
    ++counts.bounce;
  }
}

}  // namespace obscura
