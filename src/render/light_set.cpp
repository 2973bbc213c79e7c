#include "render/light_set.h"

#include <cmath>
#include <cstring>

#include "geometry/phong_lobe.h"
#include "sampling/warp.h"

namespace obscura {

namespace {
constexpr float kInvPi = 0.318309886183791f;

std::vector<double> gather(const RayScene& scene, std::vector<EmissiveTriangle>& triangles,
                           std::vector<int64_t>& first_light) {
  std::vector<double> power;
  const Scene& s = scene.scene();
  first_light.assign(s.objects.size(), -1);
  for (size_t o = 0; o < s.objects.size(); ++o) {
    const Material& m = s.materials[s.objects[o].material];
    if (!m.is_emissive()) continue;
    first_light[o] = static_cast<int64_t>(triangles.size());
    const TriangleMesh& mesh = s.objects[o].mesh;
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
      EmissiveTriangle e;
      e.p0 = mesh.positions[mesh.indices[3 * t]];
      e.e1 = mesh.positions[mesh.indices[3 * t + 1]] - e.p0;
      e.e2 = mesh.positions[mesh.indices[3 * t + 2]] - e.p0;
      const Vec3 c = cross(e.e1, e.e2);
      e.area = 0.5f * length(c);
      e.normal = c / (2.0f * e.area);
      e.emission = m.emission;
      triangles.push_back(e);
      power.push_back(static_cast<double>(e.area) * std::max(1e-8f, m.emission.luminance()));
    }
  }
  return power;
}
}  // namespace

LightSet::LightSet(const RayScene& scene) : scene_(scene) {
  std::vector<double> power = gather(scene, triangles_, first_light_of_object_);
  if (!power.empty()) select_.emplace(std::move(power));
}

LightPointSample LightSet::sample_area(float u_select, Vec2 u_point) const {
  float pmf = 0;
  const size_t i = select_->sample(u_select, &pmf);
  const EmissiveTriangle& e = triangles_[i];
  const Vec2 b = uniform_triangle(u_point);
  return {e.p0 + e.e1 * b.x + e.e2 * b.y, e.normal, e.emission, pmf / e.area};
}

float LightSet::pdf_area(uint32_t object, uint32_t triangle) const {
  if (object >= first_light_of_object_.size() || first_light_of_object_[object] < 0) return 0;
  const size_t i = static_cast<size_t>(first_light_of_object_[object]) + triangle;
  return select_->pmf(i) / triangles_[i].area;
}

size_t LightSet::memo_slots() const {
  return 1 + scene_.scene().point_lights.size() + scene_.scene().directional_lights.size();
}

namespace {
// Whether the shadow ray `make_ray()` (towards `target`) is unoccluded: from the memo slot when it
// remembers this very target (bitwise, so the very ray), else traced and remembered.
template <class MakeRay>
bool visible(const RayScene& scene, const MakeRay& make_ray, Vec3 target, ShadowMemoSlot* slot, RayCounts& counts) {
  if (slot && slot->state != 0 && std::memcmp(&slot->target, &target, sizeof target) == 0) {
    ++counts.shadow_remembered;
    return slot->state == 1;
  }
  ++counts.shadow;
  const bool v = !scene.occluded(make_ray());
  if (slot) *slot = {target, uint8_t(v ? 1 : 2)};
  return v;
}
}  // namespace

template <typename Brdf, typename BsdfPdf>
Rgb LightSet::direct(Vec3 p, Vec3 ng, Vec3 n, const Brdf& brdf, const BsdfPdf& bsdf_pdf, float u_select, Vec2 u_point,
                     bool mis_bsdf, RayCounts& counts, ShadowMemoSlot* memo) const {
  Rgb sum(0.0f);
  size_t slot = 1;  // slot 0 is the area-light sample
  if (!triangles_.empty()) {
    const LightPointSample ls = sample_area(u_select, u_point);
    const Vec3 d = ls.point - p;
    const float dist2 = dot(d, d);
    const Vec3 wi = d / std::sqrt(dist2);
    const float cos_s = dot(wi, n), cos_l = -dot(wi, ls.normal);
    if (cos_s > 0 && cos_l > 0 && dot(wi, ng) > 0) {
      if (visible(scene_, [&] { return spawn_ray_to(p, ng, ls.point); }, ls.point, memo, counts)) {
        const float pdf_solid_angle = ls.pdf_area * dist2 / cos_l;
        float weight = 1.0f;
        if (mis_bsdf) weight = power_heuristic(pdf_solid_angle, bsdf_pdf(wi, cos_s));
        sum += ls.emission * brdf(wi) * (weight * cos_s / pdf_solid_angle);
      }
    }
  }
  for (const PointLight& light : scene_.scene().point_lights) {
    ShadowMemoSlot* m = memo ? memo + slot : nullptr;
    ++slot;
    const Vec3 d = light.position - p;
    const float dist2 = dot(d, d);
    const Vec3 wi = d / std::sqrt(dist2);
    const float cos_s = dot(wi, n);
    if (cos_s <= 0 || dot(wi, ng) <= 0) continue;
    if (visible(scene_, [&] { return spawn_ray_to(p, ng, light.position); }, light.position, m, counts))
      sum += light.intensity * brdf(wi) * (cos_s / dist2);
  }
  for (const DirectionalLight& light : scene_.scene().directional_lights) {
    ShadowMemoSlot* m = memo ? memo + slot : nullptr;
    ++slot;
    const Vec3 wi = -light.direction;
    const float cos_s = dot(wi, n);
    if (cos_s <= 0 || dot(wi, ng) <= 0) continue;
    if (visible(scene_, [&] { return spawn_ray(p, ng, wi); }, wi, m, counts)) sum += light.irradiance * brdf(wi) * cos_s;
  }
  return sum;
}

Rgb LightSet::direct_lambert(Vec3 p, Vec3 ng, Vec3 n, Rgb r, float u_select, Vec2 u_point, bool mis_bsdf,
                             float bsdf_pick, RayCounts& counts, ShadowMemoSlot* memo) const {
  const Rgb f = r * kInvPi;
  return direct(
      p, ng, n, [f](Vec3) { return f; }, [bsdf_pick](Vec3, float cos_s) { return bsdf_pick * cos_s * kInvPi; },
      u_select, u_point, mis_bsdf, counts, memo);
}

Rgb LightSet::direct_glossy(Vec3 p, Vec3 ng, Vec3 n, Vec3 wo, Rgb ks, float exponent, float u_select, Vec2 u_point,
                            bool mis_bsdf, RayCounts& counts, ShadowMemoSlot* memo) const {
  const PhongLobe lobe(exponent);
  return direct(
      p, ng, n, [&](Vec3 wi) { return ks * lobe.eval(wo, wi, n); },
      [&](Vec3 wi, float) { return lobe.pdf(wo, wi, n); }, u_select, u_point, mis_bsdf, counts, memo);
}

}  // namespace obscura
