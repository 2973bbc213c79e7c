#include "bake/baker.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/frame.h"
#include "render/render_job.h"
#include "sampling/warp.h"

namespace obscura {

void BakeValues::resize(size_t n, bool with_ao) {
  obscurance.assign(n, Rgb(0.0f));
  std_error.assign(n, Rgb(0.0f));
  ao.assign(with_ao ? n : 0, 0.0f);
  rays.assign(n, 0);
  valid.assign(n, 1);
}

Baker::Baker(const RayScene& scene, const BakeElements& elements, const BakeSettings& bake,
             const ObscuranceSettings& obscurance, const RenderSettings& render, ElementKeys keys)
    : scene_(scene),
      keys_(keys),
      elements_(elements),
      bake_(bake),
      dmax_(obscurance.dmax ? *obscurance.dmax : default_dmax(scene.scene())),
      ambient_([&] {  // analytic, or shot from the lights with --ambient lightshot/local (VPLs are not baked)
        std::optional<LightShotAmbient> shot;
        return resolve_ambient(scene, obscurance, render.seed, &shot, &field_);
      }()),
      ao_from_w_(obscurance.rho == "step" && !obscurance.color_bleeding) {
  sampler_ = make_sampler(render.sampler, bake.rays, render.seed);
  falloff_ = make_falloff(obscurance.rho);
  estimator_ = std::make_unique<ObscuranceEstimator>(scene, *falloff_, *sampler_, dmax_, obscurance.color_bleeding,
                                                     ambient_.average_reflectivity, nondiffuse_settings(obscurance));
  if (bake.ao && !ao_from_w_) {
    step_ = make_falloff("step");
    // The same non-diffuse policy as W, so that --ao equals W's step-rho, no-colour estimate.
    ao_estimator_ = std::make_unique<ObscuranceEstimator>(scene, *step_, *sampler_, dmax_, false, Rgb(1.0f),
                                                          nondiffuse_settings(obscurance));
  }
  if (bake.target_error) {
    adaptive_ = std::make_unique<AdaptiveObscuranceEstimator>(*estimator_);
    if (ao_estimator_) ao_adaptive_ = std::make_unique<AdaptiveObscuranceEstimator>(*ao_estimator_);
  }
  if (elements.target == BakeTarget::Patch) {
    patch_rays_ = patch_ray_budget(elements, bake.rays);
    normals_.resize(scene.scene().objects.size());
    for (size_t o = 0; o < normals_.size(); ++o)
      if (!scene.scene().objects[o].mesh.normals.empty()) normals_[o] = vertex_normals(scene.scene().objects[o].mesh);
  }
}

Baker::~Baker() = default;

void Baker::fill_ambient(BakeValues& values) const {
  values.ambient.clear();
  if (ambient_.source != AmbientSource::kLocal || !field_) return;
  values.ambient.resize(elements_.elements.size(), Rgb(0.0f));
  for (size_t i = 0; i < elements_.elements.size(); ++i) {
    const BakeElement& e = elements_.elements[i];
    if (e.usable) values.ambient[i] = field_->at(e.position, e.normal);
  }
}

ObscuranceEstimate Baker::estimate_patch(size_t index, uint32_t rays, float* ao) const {
  const BakeElement& e = elements_.elements[index];
  const TriangleMesh& mesh = scene_.scene().objects[e.object].mesh;
  const uint32_t* tri = &mesh.indices[3 * size_t(e.triangle)];
  const std::vector<Vec3>& normals = normals_[e.object];
  // A dynamic object's patches are cut from its rest mesh; their points move with it (the element
  // itself, normal included, is already placed by its owner).
  const Transform* placed = scene_.transform(e.object);
  const uint64_t element_key = key(index);
  double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0}, ao_sum = 0;
  uint32_t traced = 0;
  for (uint32_t j = 0; j < rays; ++j) {
    // A uniform point of the sub-triangle (the square-root warp), then its parent barycentrics.
    const Vec2 up = sampler_->get_2d(element_key, j, Dim::PixelFilter);
    const float su = std::sqrt(up.x);
    const float w1 = su * (1 - up.y), w2 = su * up.y, w0 = 1 - w1 - w2;
    const Vec2 b = e.corner[0] * w0 + e.corner[1] * w1 + e.corner[2] * w2;
    const float b0 = 1 - b.x - b.y;
    Vec3 p = mesh.positions[tri[0]] * b0 + mesh.positions[tri[1]] * b.x + mesh.positions[tri[2]] * b.y;
    if (placed) p = placed->point(p);
    Vec3 ns = e.geometric_normal;
    if (!normals.empty()) {
      Vec3 n = normals[tri[0]] * b0 + normals[tri[1]] * b.x + normals[tri[2]] * b.y;
      if (placed) n = placed->normal(n);
      const float len = length(n);
      if (len > 0) ns = dot(n, e.geometric_normal) < 0 ? n / -len : n / len;
    }
    const Vec3 dir = Frame(ns).to_world(cosine_hemisphere(sampler_->get_2d(element_key, j, Dim::Obscurance)));
    // Ray j of the patch, followed through mirrors and glass by the lobe choices of sample j.
    const Rgb v = estimator_->ray_value(p, e.geometric_normal, dir, element_key, j, Dim::Obscurance, traced);
    if (ao && ao_estimator_)
      ao_sum += ao_estimator_->ray_value(p, e.geometric_normal, dir, element_key, j, Dim::Obscurance, traced).r;
    for (int c = 0; c < 3; ++c) {
      sum[c] += v[c];
      sum2[c] += double(v[c]) * v[c];
    }
  }
  ObscuranceEstimate out = ObscuranceEstimate::from_sums(sum, sum2, rays, traced);
  if (ao) *ao = ao_estimator_ ? static_cast<float>(ao_sum / rays) : out.w.r;
  return out;
}

void Baker::estimate_points(const uint32_t* indices, size_t count, ObscuranceEstimate* out) const {
  if (adaptive_) {
    for (size_t k = 0; k < count; ++k) {
      const BakeElement& e = elements_.elements[indices[k]];
      out[k] = adaptive_->estimate(e.origin, e.geometric_normal, e.normal, key(indices[k]), Dim::Obscurance,
                                   *bake_.target_error, bake_.max_rays);
    }
    return;
  }
  thread_local ObscuranceScratch scratch;
  thread_local std::vector<ObscuranceQuery> queries;
  queries.clear();
  for (size_t k = 0; k < count; ++k) {
    const BakeElement& e = elements_.elements[indices[k]];
    queries.push_back({e.origin, e.geometric_normal, e.normal, key(indices[k])});
  }
  estimator_->estimate_many(queries.data(), queries.size(), Dim::Obscurance, out, scratch);
}

bool Baker::starts_inside(size_t index, uint32_t* rays) const {
  const BakeElement& e = elements_.elements[index];
  // Inside geometry (under a box standing on the floor, in a wall) every direction meets the back
  // of a surface. One ray that escapes or meets a front face shows open space: the texel is
  // outside, and most are decided by their first ray. A majority vote over back faces marked a
  // fifth to two thirds of leaf-card texels invalid: from a card, other cards, a wall quad facing
  // away or a lamp are often seen from behind, without enclosing anything. Cut-out and blended
  // cards are no solid's boundary, so the probe goes through their back faces. Unlimited
  // distance: the enclosing object may be larger than dmax.
  const uint32_t n = bake_.invalid_probe_rays;
  if (n == 0) return false;
  constexpr int kMaxCards = 16;  // cards behind each other before a ray counts as open
  const Frame frame(e.normal);
  const Vec3 origin = offset_origin(e.origin, e.geometric_normal);
  uint32_t traced = 0;
  for (uint32_t j = 0; j < n; ++j) {
    const Vec3 dir = frame.to_world(cosine_hemisphere(sampler_->get_2d(key(index), j, Dim::BsdfDirection)));
    if (!(dot(dir, e.geometric_normal) > 0)) continue;
    ++traced;
    Ray ray{origin, dir};
    bool back = false;
    for (int layer = 0; layer < kMaxCards; ++layer) {
      Hit hit;
      ++*rays;
      if (!scene_.intersect(ray, &hit)) break;
      const SurfacePoint sp = scene_.surface(ray, hit);
      if (sp.front_face) break;
      if (!scene_.material(sp.material).is_alpha_cut()) {
        back = true;
        break;
      }
      ray = spawn_ray(sp.position, sp.geometric_normal, dir);
    }
    if (!back) return false;
  }
  return traced > 0;
}

uint64_t Baker::bake_range(size_t first, size_t last, BakeValues& values, const std::atomic<bool>* cancel,
                           bool* stopped) const {
  uint64_t rays = 0;
  *stopped = false;
  // Groups start at `first`, so a resumed bake forms the same groups.
  GroupScratch scratch;
  std::vector<uint32_t> group;
  for (size_t i0 = first; i0 < last; i0 += kGroup) {
    if (cancel && cancel->load(std::memory_order_relaxed)) {
      *stopped = true;
      return rays;
    }
    group.clear();
    for (size_t i = i0; i < std::min(last, i0 + kGroup); ++i) group.push_back(static_cast<uint32_t>(i));
    rays += bake_group(group.data(), group.size(), values, scratch);
  }
  return rays;
}

uint64_t Baker::bake_indices(const uint32_t* indices, size_t count, BakeValues& values) const {
  uint64_t rays = 0;
  GroupScratch scratch;
  for (size_t k = 0; k < count; k += kGroup) rays += bake_group(indices + k, std::min(kGroup, count - k), values, scratch);
  return rays;
}

uint64_t Baker::bake_group(const uint32_t* indices, size_t count, BakeValues& values, GroupScratch& s) const {
  uint64_t rays = 0;
  // Vertices and texels with a fixed ray count are estimated a group at a time, their rays traced
  // together (estimate_many: the same values as one at a time, except for a float ULP on tiny
  // flat scenes).
  const bool grouped = elements_.target != BakeTarget::Patch && !adaptive_;
  const bool grouped_ao = grouped && bake_.ao && !ao_from_w_ && !ao_adaptive_;
  s.w_group.resize(kGroup);
  s.ao_group.resize(kGroup);
  s.slot.resize(kGroup);  // k -> element indices[k]'s query in the group
  if (grouped) {
    s.queries.clear();
    for (size_t k = 0; k < count; ++k) {
      const BakeElement& e = elements_.elements[indices[k]];
      if (!e.usable) continue;
      s.slot[k] = s.queries.size();
      s.queries.push_back({e.origin, e.geometric_normal, e.normal, key(indices[k])});
    }
    estimator_->estimate_many(s.queries.data(), s.queries.size(), Dim::Obscurance, s.w_group.data(), s.scratch);
    if (grouped_ao)
      ao_estimator_->estimate_many(s.queries.data(), s.queries.size(), Dim::Obscurance, s.ao_group.data(), s.scratch);
  }
  for (size_t k = 0; k < count; ++k) {
    const size_t i = indices[k];
    const BakeElement& e = elements_.elements[i];
    if (!e.usable) {
      values.obscurance[i] = Rgb(0.0f);
      values.valid[i] = 0;
      continue;
    }
    float* ao = bake_.ao ? &values.ao[i] : nullptr;
    const ObscuranceEstimate w =
        grouped ? s.w_group[s.slot[k]]
        : elements_.target == BakeTarget::Patch
            ? estimate_patch(i, patch_rays_[i], ao)
            : adaptive_->estimate(e.origin, e.geometric_normal, e.normal, key(i), Dim::Obscurance, *bake_.target_error,
                                  bake_.max_rays);
    values.obscurance[i] = w.w;
    values.std_error[i] = w.standard_error();
    values.rays[i] = w.traced;
    if (bake_.ao && elements_.target != BakeTarget::Patch) {
      if (ao_from_w_) {
        values.ao[i] = w.w.r;
      } else {
        const ObscuranceEstimate a =
            grouped_ao    ? s.ao_group[s.slot[k]]
            : ao_adaptive_ ? ao_adaptive_->estimate(e.origin, e.geometric_normal, e.normal, key(i), Dim::Obscurance,
                                                    *bake_.target_error, bake_.max_rays)
                           : ao_estimator_->estimate(e.origin, e.geometric_normal, e.normal, key(i), Dim::Obscurance);
        values.ao[i] = a.w.r;
        values.rays[i] += a.traced;
      }
    }
    if (elements_.target == BakeTarget::Atlas) {
      uint32_t probe = 0;
      values.valid[i] = starts_inside(i, &probe) ? 0 : 1;
      values.rays[i] += probe;
    }
    rays += values.rays[i];
  }
  return rays;
}

uint64_t Baker::key(size_t index) const {
  if (keys_ == ElementKeys::kIndex) return index;
  const uint32_t object = elements_.elements[index].object;
  return (uint64_t{object} << 32) | uint64_t(index - elements_.first_of_object[object]);
}

}  // namespace obscura
