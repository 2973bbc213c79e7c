#include "render/light_shooting.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <tbb/parallel_for.h>

#include "core/frame.h"
#include "core/json_values.h"
#include "geometry/lobes.h"
#include "geometry/phong_lobe.h"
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

// What one chunk of paths adds up; chunks are merged in path order.
struct ChunkTally {
  double e[3] = {0, 0, 0}, r[3] = {0, 0, 0};          // every hit
  double e_later[3] = {0, 0, 0}, r_later[3] = {0, 0, 0};  // second and later hits
  uint64_t hits = 0, rays = 0;
  std::vector<VirtualPointLight> vpls;
  std::vector<PhotonArrival> arrivals;
};

constexpr uint32_t kChunkPaths = 4096;
constexpr uint32_t kChunksPerWave = 32;  // bounds the arrivals held at once

}  // namespace

LightShotAmbient shoot_from_lights(const RayScene& scene, uint32_t paths, uint64_t seed, uint32_t vpl_count,
                                   const PhotonSink& sink) {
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
  const Bounds3 bounds = s.shared_bounds();  // the same disc at every frame of an animation
  const float radius = bounds.empty() ? 1.0f : 0.5f * length(bounds.diagonal()) * 1.01f;
  for (uint32_t i = 0; i < s.directional_lights.size(); ++i)
    sources.push_back({Source::kDirectional, i, mean(s.directional_lights[i].irradiance) * radius * radius});
  std::vector<double> weights;
  for (const Source& src : sources) weights.push_back(src.power);
  if (sources.empty()) return out;
  const Distribution1D choose(weights);
  const uint32_t vpls = std::min(vpl_count, out.paths);

  auto shoot_path = [&](uint32_t k, ChunkTally& t) {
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
    ++t.rays;
    for (uint32_t bounce = 1; bounce <= kMaxBounces; ++bounce) {
      Hit hit;
      if (!scene.intersect(ray, &hit)) break;
      const SurfacePoint sp = scene.surface(ray, hit);
      const Material& m = scene.material(sp.material);
      if (!m.two_sided && !sp.front_face) break;
      ++t.hits;
      if (sink) t.arrivals.push_back({sp.position, sp.geometric_normal, w, k, bounce});
      const Rgb rd = m.diffuse_reflectivity(sp.uv);
      for (int c = 0; c < 3; ++c) {
        t.e[c] += w[c];
        t.r[c] += double(w[c]) * rd[c];
        if (bounce > 1) {
          t.e_later[c] += w[c];
          t.r_later[c] += double(w[c]) * rd[c];
        }
      }
      if (bounce == 1 && k < vpls && !rd.is_black())
        t.vpls.push_back({sp.position, sp.shading_normal, w * rd / float(vpls)});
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
        case Lobe::kGlossy: {
          const PhongLobe phong(m.glossy_exponent);
          dir = phong.sample(-ray.direction, sp.shading_normal, u2(bounce, Dim::BsdfDirection));
          const bool above = dot(dir, sp.shading_normal) > 0 && dot(dir, ng) > 0;
          lobe = above ? m.glossy_color * phong.sample_weight(dir, sp.shading_normal) : Rgb(0.0f);
          break;
        }
        case Lobe::kAbsorbed: lobe = Rgb(0.0f); break;
      }
      const float q = std::min(1.0f, lobe.max_component());
      if (!(q > 0) || u1(bounce, Dim::RussianRoulette) >= q) break;
      w = w * lobe / q;
      ray = spawn_ray(sp.position, ng, dir);
      ++t.rays;
    }
  };

  double e[3] = {0, 0, 0}, r[3] = {0, 0, 0}, e_later[3] = {0, 0, 0}, r_later[3] = {0, 0, 0};
  const uint32_t chunks = (out.paths + kChunkPaths - 1) / kChunkPaths;
  std::vector<ChunkTally> wave;
  for (uint32_t first = 0; first < chunks; first += kChunksPerWave) {
    const uint32_t count = std::min(kChunksPerWave, chunks - first);
    wave.assign(count, ChunkTally{});
    tbb::parallel_for(uint32_t(0), count, [&](uint32_t i) {
      const uint32_t k0 = (first + i) * kChunkPaths, k1 = std::min(out.paths, k0 + kChunkPaths);
      for (uint32_t k = k0; k < k1; ++k) shoot_path(k, wave[i]);
    });
    for (ChunkTally& t : wave) {  // in path order
      for (int c = 0; c < 3; ++c) {
        e[c] += t.e[c], r[c] += t.r[c];
        e_later[c] += t.e_later[c], r_later[c] += t.r_later[c];
      }
      out.hits += t.hits;
      out.rays += t.rays;
      out.vpls.insert(out.vpls.end(), t.vpls.begin(), t.vpls.end());
      if (sink && !t.arrivals.empty()) sink(t.arrivals.data(), t.arrivals.size());
    }
  }
  for (int c = 0; c < 3; ++c) {
    out.average_reflectivity[c] = e[c] > 0 ? float(r[c] / e[c]) : 0.0f;
    out.later_average_reflectivity[c] = e_later[c] > 0 ? float(r_later[c] / e_later[c]) : 0.0f;
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

nlohmann::json to_json(const LightShotAmbient& shot) {
  return {{"Rave", to_json_array(shot.average_reflectivity)},
          {"Rave_later_hits", to_json_array(shot.later_average_reflectivity)},
          {"paths", shot.paths},
          {"hits", shot.hits},
          {"rays", shot.rays},
          {"seconds", shot.seconds},
          {"vpls", shot.vpls.size()}};
}

}  // namespace obscura
