#include "render/light_shooting.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/frame.h"
#include "core/json_values.h"
#include "geometry/lobes.h"
#include "sampling/distribution.h"
#include "sampling/hash.h"
#include "sampling/sampler.h"
#include "sampling/warp.h"

namespace obscura {

namespace {

constexpr uint32_t kMaxBounces = 32;

float mean(Rgb c) { return (c.r + c.g + c.b) / 3.0f; }

// One emitter kind to start a path from: all area lights together, or one point or directional light.
struct Source {
  enum Kind { kArea, kPoint, kDirectional } kind;
  uint32_t index;
  float power;  // mean over channels, flux / pi
};

}  // namespace

LightShotAmbient shoot_from_lights(const RayScene& scene, uint32_t paths, uint64_t seed, uint32_t vpl_count) {
  const auto start = std::chrono::steady_clock::now();
  const Scene& s = scene.scene();
  const LightSet lights(scene);
  LightShotAmbient out;
  out.paths = std::max(paths, 1u);

  std::vector<Source> sources;
  double area_power = 0;
  for (const SceneObject& o : s.objects) area_power += o.mesh.area() * mean(s.materials[o.material].emission);
  if (lights.has_area_lights() && area_power > 0) sources.push_back({Source::kArea, 0, float(area_power)});
  for (uint32_t i = 0; i < s.point_lights.size(); ++i)
    sources.push_back({Source::kPoint, i, 4 * mean(s.point_lights[i].intensity)});
  const Bounds3 bounds = scene.bounds();
  const float radius = bounds.empty() ? 1.0f : 0.5f * length(bounds.diagonal()) * 1.01f;
  for (uint32_t i = 0; i < s.directional_lights.size(); ++i)
    sources.push_back({Source::kDirectional, i, mean(s.directional_lights[i].irradiance) * radius * radius});

  std::vector<std::vector<uint8_t>> reached(s.objects.size());
  for (size_t o = 0; o < s.objects.size(); ++o) {
    reached[o].assign(s.objects[o].mesh.triangle_count(), 0);
    out.total_area += s.objects[o].mesh.area();
  }
  std::vector<double> weights;
  for (const Source& src : sources) weights.push_back(src.power);
  if (sources.empty()) return out;
  const Distribution1D choose(weights);

  double e[3] = {0, 0, 0}, r[3] = {0, 0, 0};          // every hit
  double e_later[3] = {0, 0, 0}, r_later[3] = {0, 0, 0};  // second and later hits
  const uint32_t vpls = std::min(vpl_count, out.paths);
  for (uint32_t k = 0; k < out.paths; ++k) {
    const uint64_t path_key = hash_combine(seed, k);
    // The sampler's named dimensions per bounce (sampling/sampler.h), each with a 1-D stream
    // apart from its 2-D pair, as Sampler::get_1d and get_2d: three hashed numbers per dimension.
    auto slot = [&](uint32_t bounce, uint32_t dim, uint32_t stream) {
      return hash_to_float(hash_combine(path_key, (bounce * Dim::kDimsPerBounce + dim) * 3 + stream));
    };
    auto u1 = [&](uint32_t bounce, uint32_t dim) { return slot(bounce, dim, 2); };
    auto u2 = [&](uint32_t bounce, uint32_t dim) { return Vec2(slot(bounce, dim, 0), slot(bounce, dim, 1)); };
    float pmf = 0;
    const Source& src = sources[choose.sample(u1(0, Dim::LightSelect), &pmf)];
    Ray ray;
    Rgb w;
    if (src.kind == Source::kArea) {
      const LightPointSample ls = lights.sample_area(u1(0, Dim::LightPoint), u2(0, Dim::LightPoint));
      const Vec3 dir = Frame(ls.normal).to_world(cosine_hemisphere(u2(0, Dim::BsdfDirection)));
      ray = spawn_ray(ls.point, ls.normal, dir);
      w = ls.emission / (ls.pdf_area * pmf);  // Le A / pmf: flux / pi
    } else if (src.kind == Source::kPoint) {
      const PointLight& p = s.point_lights[src.index];
      ray = Ray{p.position, uniform_sphere(u2(0, Dim::BsdfDirection))};
      w = p.intensity * (4.0f / pmf);
    } else {
      const DirectionalLight& d = s.directional_lights[src.index];
      const Frame frame(d.direction);
      const Vec2 disk = u2(0, Dim::LightPoint);
      const float rr = radius * std::sqrt(disk.x), phi = 2 * 3.14159265f * disk.y;
      const Vec3 origin = bounds.center() - d.direction * (2 * radius) +
                          frame.to_world(Vec3(rr * std::cos(phi), rr * std::sin(phi), 0));
      ray = Ray{origin, d.direction};
      w = d.irradiance * (radius * radius / pmf);
    }
    ++out.rays;
    for (uint32_t bounce = 1; bounce <= kMaxBounces; ++bounce) {
      Hit hit;
      if (!scene.intersect(ray, &hit)) break;
      const SurfacePoint sp = scene.surface(ray, hit);
      const Material& m = scene.material(sp.material);
      if (!m.two_sided && !sp.front_face) break;
      ++out.hits;
      reached[hit.object][hit.triangle] = 1;
      const Rgb rd = m.diffuse_reflectivity(sp.uv);
      for (int c = 0; c < 3; ++c) {
        e[c] += w[c];
        r[c] += double(w[c]) * rd[c];
        if (bounce > 1) {
          e_later[c] += w[c];
          r_later[c] += double(w[c]) * rd[c];
        }
      }
      if (bounce == 1 && k < vpls && !rd.is_black())
        out.vpls.push_back({sp.position, sp.shading_normal, w * rd / float(vpls)});
      // One lobe by its fraction; Russian roulette by the lobe's colour.
      const Rgb tint = m.tint(sp.uv);
      Vec3 dir, ng = sp.geometric_normal;
      Rgb lobe;
      switch (choose_lobe(m.lobe_fractions(), u1(bounce, Dim::LobeChoice))) {
        case Lobe::kDiffuse:
          dir = Frame(sp.shading_normal).to_world(cosine_hemisphere(u2(bounce, Dim::BsdfDirection)));
          lobe = tint;
          break;
        case Lobe::kSpecular:
          dir = reflect(-ray.direction, sp.shading_normal);
          lobe = m.specular_color;
          break;
        case Lobe::kTransparent:
          dir = sample_dielectric(-ray.direction, sp.shading_normal, sp.front_face, m.ior, u1(bounce, Dim::BsdfDirection))
                    .direction;
          lobe = m.transmission_color;
          break;
        case Lobe::kTranslucent:
          dir = Frame(-sp.shading_normal).to_world(cosine_hemisphere(u2(bounce, Dim::BsdfDirection)));
          lobe = tint * m.transmission_color;
          break;
        case Lobe::kAbsorbed: lobe = Rgb(0.0f); break;
      }
      const float q = std::min(1.0f, lobe.max_component());
      if (!(q > 0) || u1(bounce, Dim::RussianRoulette) >= q) break;
      w = w * lobe / q;
      ray = spawn_ray(sp.position, ng, dir);
      ++out.rays;
    }
  }
  for (size_t o = 0; o < s.objects.size(); ++o)
    for (size_t t = 0; t < reached[o].size(); ++t)
      if (reached[o][t]) out.area_reached += s.objects[o].mesh.triangle_area(t);
  if (out.valid()) {
    const double k = out.paths;
    for (int c = 0; c < 3; ++c) {
      out.average_reflectivity[c] = e[c] > 0 ? float(r[c] / e[c]) : 0.0f;
      out.ambient_intensity[c] = float(e[c] / k / out.area_reached);
      out.ambient_intensity_no_color_bleeding[c] = float(r[c] / k / out.area_reached);
      out.later_average_reflectivity[c] = e_later[c] > 0 ? float(r_later[c] / e_later[c]) : 0.0f;
      out.later_ambient_intensity[c] = float(e_later[c] / k / out.area_reached);
      out.later_ambient_intensity_no_color_bleeding[c] = float(r_later[c] / k / out.area_reached);
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

nlohmann::json to_json(const LightShotAmbient& shot) {
  return {{"Rave", to_json_array(shot.average_reflectivity)},
          {"IA", {{"color_bleeding", to_json_array(shot.ambient_intensity)},
                  {"no_color_bleeding", to_json_array(shot.ambient_intensity_no_color_bleeding)}}},
          {"Rave_later_hits", to_json_array(shot.later_average_reflectivity)},
          {"IA_later_hits", {{"color_bleeding", to_json_array(shot.later_ambient_intensity)},
                             {"no_color_bleeding", to_json_array(shot.later_ambient_intensity_no_color_bleeding)}}},
          {"area_reached", shot.area_reached},
          {"total_area", shot.total_area},
          {"paths", shot.paths},
          {"hits", shot.hits},
          {"rays", shot.rays},
          {"seconds", shot.seconds},
          {"vpls", shot.vpls.size()}};
}

}  // namespace obscura
