#include "render/obscurance_integrator.h"

#include <algorithm>
#include <cmath>

#include "geometry/lobes.h"
#include "obscurance/inner_obscurance.h"
#include "render/pixel_obscurance_cache.h"
#include "sampling/hash.h"

namespace obscura {

namespace {
enum Aov { kFinal, kObscurance, kDiffuse, kDirect, kIndirect, kSpecular, kAovCount };

// The sampler element of a hit's obscurance rays: one per pixel sample, bounce and side.
uint64_t obscurance_element(uint64_t pixel, uint32_t sample, uint32_t depth, int side) {
  return hash_combine(hash_combine(pixel, sample), depth * 2 + side);
}
}

ObscuranceIntegrator::ObscuranceIntegrator(const IntegratorInputs& inputs)
    : in_(inputs),
      pixel_sampler_(make_sampler(inputs.render.sampler, inputs.render.spp, inputs.render.seed)),
      obscurance_sampler_(make_sampler(inputs.render.sampler, inputs.obscurance.rays, mix64(inputs.render.seed + 1))),
      inner_sampler_(make_sampler(inputs.render.sampler, inputs.obscurance.rays, mix64(inputs.render.seed + 2))),
      falloff_(make_falloff(inputs.obscurance.rho)),
      estimator_(std::make_unique<ObscuranceEstimator>(inputs.scene, *falloff_, *obscurance_sampler_, inputs.dmax,
                                                        inputs.obscurance.color_bleeding,
                                                        inputs.w_open_reflectivity(),
                                                        nondiffuse_settings(inputs.obscurance))) {
  if (inputs.obscurance.target_error) adaptive_ = std::make_unique<AdaptiveObscuranceEstimator>(*estimator_);
}

Rgb ObscuranceIntegrator::expanded_direct(const IntegratorInputs& lighting, Vec3 p, Vec3 ng, Vec3 ns, Rgb r,
                                          uint64_t element, RayCounts& counts) const {
  // Radiance R / pi * sum of Phi_v cos_p cos_v / d^2 over every visible VPL, at any distance: the
  // ambient term no longer holds the first bounce (render_job), so a VPL left out would be light
  // lost. d^2 is clamped at (dmax / 10)^2 so that points next to a VPL do not spike (the usual
  // instant-radiosity bias); in bench/RESULTS.md 0.1 dmax beat 0.03 and 0.3.
  const float clamp2 = in_.dmax * in_.dmax * 0.01f;
  // A systematic subset: every stride-th VPL from a hashed start, so each is visited with
  // probability 1 / stride and the sum times stride is unbiased (the VPLs are in random order).
  const std::vector<VirtualPointLight>& vpls = *lighting.vpls;
  const size_t n = vpls.size(), wanted = in_.obscurance.vpl_samples;
  const double stride = wanted == 0 || wanted >= n ? 1.0 : double(n) / wanted;
  const double start = stride * hash_to_float(hash_combine(element, 0x56504c));
  Rgb sum(0.0f);
  for (double x = start; x < double(n); x += stride) {
    const VirtualPointLight& v = vpls[size_t(x)];
    const Vec3 d = v.position - p;
    const float dist2 = dot(d, d);
    if (!(dist2 > 0)) continue;
    const Vec3 dir = d / std::sqrt(dist2);
    const float cos_p = dot(ns, dir), cos_v = -dot(v.normal, dir);
    if (cos_p <= 0 || cos_v <= 0 || dot(ng, dir) <= 0) continue;
    ++counts.shadow;
    if (in_.scene.occluded(spawn_ray_to(p, ng, offset_origin(v.position, v.normal)))) continue;
    sum += v.power * (cos_p * cos_v / std::max(dist2, clamp2));
  }
  return r * sum * float(stride / 3.14159265);
}

struct ObscuranceIntegrator::Batch {
  std::vector<ObscuranceQuery> queries;
  std::vector<uint32_t> side_of;  // per query: the side (index into RecordedPaths::sides) it fills
  std::vector<ObscuranceEstimate> estimates;
  ObscuranceScratch scratch;
};

void ObscuranceIntegrator::first_hit_obscurance(const CameraSample* samples, size_t count,
                                                std::optional<ObscuranceEstimate>* out, SurfacePoint* hits) const {
  thread_local std::vector<ObscuranceQuery> queries;
  thread_local std::vector<size_t> sample_of;
  thread_local std::vector<ObscuranceEstimate> estimates;
  thread_local ObscuranceScratch scratch;
  queries.clear();
  sample_of.clear();
  for (size_t i = 0; i < count; ++i) {
    // The conditions under which record_path() estimates W at depth 0, side 0.
    out[i].reset();
    Hit h;
    if (!in_.scene.intersect(samples[i].ray, &h)) continue;
    const SurfacePoint sp = in_.scene.surface(samples[i].ray, h);
    const Material& m = in_.scene.material(sp.material);
    if ((!m.two_sided && !sp.front_face) || (m.tint(sp.uv) * m.diffuse + m.glossy_reflectivity()).is_black()) continue;
    hits[i] = sp;
    queries.push_back({sp.position, sp.geometric_normal, sp.shading_normal,
                       obscurance_element(samples[i].pixel, samples[i].sample, 0, 0)});
    sample_of.push_back(i);
  }
  estimates.resize(queries.size());
  estimator_->estimate_many(queries.data(), queries.size(), Dim::Obscurance, estimates.data(), scratch);
  for (size_t q = 0; q < queries.size(); ++q) out[sample_of[q]] = estimates[q];
}

void ObscuranceIntegrator::trace(const Ray& camera_ray, uint64_t pixel, uint32_t sample, Rgb* aovs,
                                 RayCounts& counts) const {
  const CameraSample cs{camera_ray, pixel, sample};
  trace_many(&cs, 1, aovs, counts);
}

void ObscuranceIntegrator::trace_many(const CameraSample* samples, size_t count, Rgb* aovs, RayCounts& counts) const {
  // One per thread, kept warm: a batch allocates nothing once its vectors have grown.
  thread_local RecordedPaths paths;
  paths.clear();
  record_many(samples, count, paths, counts);
  shade_many(samples, count, paths, 0, in_, aovs, counts);
}

void ObscuranceIntegrator::record_many(const CameraSample* samples, size_t count, RecordedPaths& paths,
                                       RayCounts& counts) const {
  thread_local Batch batch;
  batch.queries.clear();
  batch.side_of.clear();
  for (size_t i = 0; i < count; ++i) record_path(samples[i], paths, counts, batch);
  batch.estimates.resize(batch.queries.size());
  estimator_->estimate_many(batch.queries.data(), batch.queries.size(), Dim::Obscurance, batch.estimates.data(),
                            batch.scratch);
  for (size_t q = 0; q < batch.queries.size(); ++q) {
    counts.obscurance += batch.estimates[q].traced;
    paths.sides[batch.side_of[q]].w = batch.estimates[q].w;
  }
}

void ObscuranceIntegrator::record_path(const CameraSample& cs, RecordedPaths& paths, RayCounts& counts,
                                       Batch& batch) const {
  const RayScene& scene = in_.scene;
  const uint64_t pixel = cs.pixel;
  const uint32_t sample = cs.sample;
  Ray ray = cs.ray;
  Rgb throughput(1.0f);
  ++counts.camera;
  for (uint32_t depth = 0; depth < in_.render.max_depth; ++depth) {
    Hit hit;
    if (!scene.intersect(ray, &hit)) break;
    const SurfacePoint sp = scene.surface(ray, hit);
    const Material& m = scene.material(sp.material);
    const uint32_t dim = depth * Dim::kDimsPerBounce;
    RecordedHit& rh = paths.hits.emplace_back();
    rh.throughput = throughput;
    rh.material = sp.material;
    rh.first_side = static_cast<uint32_t>(paths.sides.size());
    rh.depth = static_cast<uint8_t>(depth);
    rh.front_face = sp.front_face;
    // Diffuse reflection and diffuse transmission share the same recipe on opposite sides.
    // One-sided materials are black from behind.
    if (!m.two_sided && !sp.front_face) break;
    const Rgb tint = m.tint(sp.uv);
    // Per side, what multiplies direct light and what multiplies IA W: the same on the front; on
    // the back the leaf's translucency factor may differ from the lobe's fraction (6.2.3).
    // A glossy lobe reflects as a diffuse one of its colour here, direct light and IA W alike (an
    // obscurance has no viewing direction to be glossy about).
    const Rgb lobes[2] = {tint * m.diffuse + m.glossy_reflectivity(), tint * m.transmission_color * m.translucent};
    const Rgb ambient_lobes[2] = {lobes[0], tint * m.transmission_color * m.back_obscurance_factor()};
    for (int side = 0; side < 2; ++side) {
      const Rgb r = lobes[side], r_ambient = ambient_lobes[side];
      if (r.is_black() && r_ambient.is_black()) continue;
      RecordedSide rs;
      rs.position = sp.position;
      rs.ng = side == 0 ? sp.geometric_normal : -sp.geometric_normal;
      rs.ns = side == 0 ? sp.shading_normal : -sp.shading_normal;
      rs.side = static_cast<uint8_t>(side);
      const uint64_t element = obscurance_element(pixel, sample, depth, side);
      if (side == 1 && m.has_inner_obscurance()) {
        // A solid translucent material (6.2.3): no direct light, the inner obscurance of eq. 6.1.
        const InnerObscuranceEstimate g = estimate_inner_obscurance(scene, *inner_sampler_, sp.position, rs.ng, rs.ns,
                                                                    m.inner_dmax, element, Dim::Obscurance);
        counts.obscurance += g.traced;
        rs.kind = RecordedSide::kInner;
        rs.w = Rgb(g.g);
      } else {
        rs.r = r;
        rs.r_ambient = r_ambient;
        if (!r.is_black()) {
          rs.u_light = pixel_sampler_->get_2d(pixel, sample, dim + Dim::LightPoint);
          rs.u_select = pixel_sampler_->get_1d(pixel, sample, dim + Dim::LightSelect);
        }
        // W now when cached (--sparse) or adaptive, else once the batch's paths are done.
        Rgb cached;
        if (depth == 0 && side == 0 && in_.sparse && in_.sparse->lookup(pixel, sp, &cached)) {
          ++counts.sparse_lookups;  // W from the sparse cache: no rays
          rs.w = cached;
        } else if (adaptive_) {
          const ObscuranceEstimate w = adaptive_->estimate(sp.position, rs.ng, rs.ns, element, Dim::Obscurance,
                                                           *in_.obscurance.target_error, in_.obscurance.max_rays);
          counts.record_batches(w.rays / adaptive_->batch_rays());
          counts.obscurance += w.traced;
          rs.w = w.w;
        } else {
          batch.queries.push_back({sp.position, rs.ng, rs.ns, element});
          batch.side_of.push_back(static_cast<uint32_t>(paths.sides.size()));
        }
      }
      paths.sides.push_back(rs);
      ++rh.side_count;
    }

    // One continuation ray: a mirror or glass lobe chosen by its share of their sum, weighted by
    // the sum, so rays do not multiply (the diffuse and translucent lobes were recorded above).
    const LobeFractions delta{0, m.specular, m.transparent, 0};
    if (!(delta.sum() > 0)) break;
    const Vec3 wo = -ray.direction;
    Vec3 dir;
    if (choose_lobe_scaled(delta, pixel_sampler_->get_1d(pixel, sample, dim + Dim::LobeChoice)) == Lobe::kSpecular) {
      dir = reflect(wo, sp.shading_normal);
      throughput *= m.specular_color * delta.sum();
    } else {
      dir = sample_dielectric(wo, sp.shading_normal, sp.front_face, m.ior,
                              pixel_sampler_->get_1d(pixel, sample, dim + Dim::BsdfDirection))
                .direction;
      throughput *= m.transmission_color * delta.sum();
    }
    if (throughput.is_black()) break;
    ray = spawn_ray(sp.position, sp.geometric_normal, dir);
    ++counts.specular;
  }
  paths.first_hit.push_back(static_cast<uint32_t>(paths.hits.size()));
}

void ObscuranceIntegrator::shade_many(const CameraSample* samples, size_t count, const RecordedPaths& paths,
                                      size_t first, const IntegratorInputs& lighting, Rgb* aovs,
                                      RayCounts& counts, ShadowMemoSlot* shadow_memo) const {
  const size_t memo_slots = shadow_memo ? lighting.lights.memo_slots() : 0;
  for (size_t i = 0; i < count; ++i) {
    const uint64_t pixel = samples[i].pixel;
    const uint32_t sample = samples[i].sample;
    Rgb* out = aovs + i * kAovCount;
    for (uint32_t h = paths.first_hit[first + i]; h < paths.first_hit[first + i + 1]; ++h) {
      const RecordedHit& rh = paths.hits[h];
      const bool primary = rh.depth == 0;
      const Material& m = lighting.scene.material(rh.material);  // the frame's emission
      Rgb light(0.0f);  // what this hit sends towards the previous vertex
      if (m.is_emissive() && rh.front_face) {
        light += m.emission;
        if (primary) out[kDirect] += m.emission;
      }
      for (uint32_t k = rh.first_side; k < rh.first_side + rh.side_count; ++k) {
        const RecordedSide& rs = paths.sides[k];
        if (rs.kind == RecordedSide::kInner) {
          const Rgb indirect = m.absorption * m.translucent * lighting.average_reflectivity *
                               lighting.ambient_at(rs.position, rs.ns) * rs.w;
          light += indirect;
          if (primary) out[kIndirect] += indirect;
          continue;
        }
        Rgb direct(0.0f);
        if (!rs.r.is_black()) {
          direct = lighting.lights.direct_lambert(rs.position, rs.ng, rs.ns, rs.r, rs.u_select, rs.u_light, false, 1.0f, counts,
                                                  shadow_memo ? shadow_memo + k * memo_slots : nullptr);
        }
        Rgb indirect = rs.r_ambient * lighting.ambient_at(rs.position, rs.ng) * rs.w;
        if (lighting.vpls && !rs.r.is_black())
          indirect += expanded_direct(lighting, rs.position, rs.ng, rs.ns, rs.r,
                                      obscurance_element(pixel, sample, rh.depth, rs.side), counts);
        light += direct + indirect;
        if (primary) {
          out[kDirect] += direct;
          out[kIndirect] += indirect;
          if (rs.side == 0) {
            out[kDiffuse] += rs.r;
            out[kObscurance] += rs.w;
          }
        }
      }
      out[kFinal] += rh.throughput * light;
      if (!primary) out[kSpecular] += rh.throughput * light;
    }
  }
}

}  // namespace obscura
