#include "obscurance/estimator.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/frame.h"
#include "core/no_init.h"
#include "geometry/lobes.h"
#include "sampling/cosine_directions.h"
#include "sampling/warp.h"

namespace obscura {

ObscuranceEstimate ObscuranceEstimate::from_sums(const double sum[3], const double sum2[3], uint32_t rays,
                                                 uint32_t traced) {
  ObscuranceEstimate e;
  e.rays = rays;
  e.traced = traced;
  if (rays == 0) return e;
  for (int c = 0; c < 3; ++c) {
    const double mean = sum[c] / rays;
    e.w[c] = static_cast<float>(mean);
    e.variance[c] = rays > 1 ? static_cast<float>(std::max(0.0, sum2[c] - rays * mean * mean) / (rays - 1)) : 0.0f;
  }
  return e;
}

Rgb ObscuranceEstimate::standard_error() const {
  if (rays == 0) return Rgb(0.0f);
  return {std::sqrt(variance.r / rays), std::sqrt(variance.g / rays), std::sqrt(variance.b / rays)};
}

ObscuranceEstimator::ObscuranceEstimator(const RayScene& scene, const Falloff& falloff, const Sampler& sampler,
                                         float dmax, bool color_bleeding, Rgb average_reflectivity,
                                         NonDiffuseSettings nondiffuse)
    : scene_(scene),
      falloff_(falloff),
      sampler_(sampler),
      dmax_(dmax),
      color_bleeding_(color_bleeding),
      open_value_(color_bleeding ? average_reflectivity : Rgb(1.0f)),
      nondiffuse_(nondiffuse) {
  const auto& objects = scene.scene().objects;
  special_.resize(objects.size());
  reflectivity_.resize(objects.size());
  for (size_t i = 0; i < objects.size(); ++i) {
    const Material& m = scene.material(objects[i].material);
    reflectivity_[i] = {m.color * m.diffuse, m.color_texture != nullptr};
    special_[i] = !m.is_purely_diffuse();
    any_special_ = any_special_ || special_[i];
  }
}

float ObscuranceEstimator::rho(float d) const {
  if (!(d < dmax_)) return 1.0f;
  float r;
  falloff_.evaluate(&d, 1, dmax_, &r);
  return r;
}

Rgb ObscuranceEstimator::follow(Ray ray, Hit hit, uint64_t element, uint32_t index, uint32_t dimension,
                                uint32_t& traced) const {
  const NonDiffusePolicy policy = nondiffuse_.policy;
  const float first = hit.t;  // P-Q: the distance of policy (a)
  float travelled = 0;        // segments before the current one
  Rgb weight(1.0f);
  for (uint32_t event = 0;; ++event) {
    const float total = travelled + hit.t;
    const SurfacePoint sp = scene_.surface(ray, hit);
    const Material& m = scene_.material(sp.material);
    const float d = policy == NonDiffusePolicy::kReflectDistance ? first : total;
    // A diffuse surface is an occluder without a choice: R(Q) (or 1) times rho.
    if (m.is_purely_diffuse()) return weight * (color_bleeding_ ? m.diffuse_reflectivity(sp.uv) : Rgb(1.0f)) * rho(d);
    LobeFractions lobes = m.lobe_fractions();
    // Without colour bleeding every opaque hit is an occluder, whatever its albedo: the absorbed
    // remainder counts as diffuse.
    if (!color_bleeding_) lobes.diffuse = 1.0f - (lobes.specular + lobes.transparent + lobes.translucent + lobes.glossy);
    const uint32_t bounce = dimension + event * Dim::kDimsPerBounce;
    Vec3 dir;
    switch (choose_lobe(lobes, sampler_.get_1d(element, index, bounce + Dim::LobeChoice))) {
      case Lobe::kDiffuse: return weight * (color_bleeding_ ? m.tint(sp.uv) : Rgb(1.0f)) * rho(d);
      case Lobe::kSpecular:
        if (policy == NonDiffusePolicy::kAmbient) return weight * open_value_;
        dir = reflect(-ray.direction, sp.shading_normal);
        if (color_bleeding_) weight *= m.specular_color;
        break;
      case Lobe::kTransparent:
        if (policy == NonDiffusePolicy::kAmbient) return weight * open_value_;
        dir = sample_dielectric(-ray.direction, sp.shading_normal, sp.front_face, m.ior,
                                sampler_.get_1d(element, index, bounce + Dim::BsdfDirection))
                  .direction;
        if (color_bleeding_) weight *= m.transmission_color;
        break;
      case Lobe::kTranslucent: return weight * open_value_ * nondiffuse_.translucent_occluder;  // rho = 1
      // An obscurance has no viewer to be glossy towards: the lobe occludes as a diffuse one.
      case Lobe::kGlossy: return weight * (color_bleeding_ ? m.glossy_color : Rgb(1.0f)) * rho(d);
      case Lobe::kAbsorbed: return Rgb(0.0f);
    }
    if (event + 1 >= nondiffuse_.max_events) return weight * open_value_;
    // (b) limits the whole path to dmax; (a) limits each segment to dmax and keeps rho(P-Q).
    const float tmax = policy == NonDiffusePolicy::kReflectSum ? dmax_ - total : dmax_;
    if (!(tmax > 0)) return weight * open_value_;
    ray = spawn_ray(sp.position, sp.geometric_normal, dir, tmax);
    travelled = total;
    ++traced;
    if (!scene_.intersect(ray, &hit))
      return policy == NonDiffusePolicy::kReflectDistance ? weight * open_value_ * rho(first) : weight * open_value_;
  }
}

Rgb ObscuranceEstimator::reflectivity_at(const Ray& ray, const Hit& hit) const {
  const ObjectReflectivity& o = reflectivity_[hit.object];
  if (!o.textured) return o.constant;  // no need for the hit's uv
  return scene_.material(scene_.scene().objects[hit.object].material).diffuse_reflectivity(scene_.surface(ray, hit).uv);
}

Rgb ObscuranceEstimator::ray_value(Vec3 p, Vec3 ng, Vec3 dir, uint64_t element, uint32_t index, uint32_t dimension,
                                   uint32_t& traced) const {
  if (!(dot(dir, ng) > 0)) return Rgb(0.0f);
  const Ray ray{offset_origin(p, ng), dir, dmax_};
  ++traced;
  // The same steps as one ray of estimate(): any-hit only where every occluder is opaque and diffuse.
  if (falloff_.is_step() && !any_special_) return scene_.occluded(ray) ? Rgb(0.0f) : open_value_;
  Hit hit;
  const bool found = scene_.intersect(ray, &hit);
  float distance = dmax_;
  Rgb reflectivity;
  const Outcome outcome = classify(ray, found, hit, element, index, dimension, traced, distance, reflectivity);
  return value(outcome, outcome == kHit ? rho(distance) : 0.0f, reflectivity);
}

ObscuranceEstimator::Outcome ObscuranceEstimator::classify(const Ray& ray, bool found, const Hit& hit,
                                                           uint64_t element, uint32_t index, uint32_t dimension,
                                                           uint32_t& traced, float& distance, Rgb& reflectivity) const {
  if (!found) return kOpen;
  if (any_special_ && special_[hit.object]) {
    reflectivity = follow(ray, hit, element, index, dimension, traced);
    return kFollowed;
  }
  distance = hit.t;
  if (color_bleeding_) reflectivity = reflectivity_at(ray, hit);
  return kHit;
}

namespace {

// Cosine-distributed directions of a sample set around `frame`: a loop of plain arithmetic the
// compiler vectorises (the same code for estimate and estimate_many, so both give the same bits).
void hemisphere_directions(const Frame& frame, const Vec2* u, uint32_t n, Vec3* dirs) {
  for (uint32_t k = 0; k < n; ++k) dirs[k] = frame.to_world(cosine_hemisphere(u[k]));
}

void accumulate(const Rgb& value, double sum[3], double sum2[3]) {
  for (int c = 0; c < 3; ++c) {
    sum[c] += value[c];
    sum2[c] += double(value[c]) * value[c];
  }
}

}  // namespace

ObscuranceEstimate ObscuranceEstimator::estimate(Vec3 p, Vec3 ng, Vec3 ns, uint64_t element,
                                                 uint32_t dimension) const {
  const Frame frame(ns);
  const uint32_t n = sampler_.count();
  constexpr uint32_t kStack = 64;
  NoInit<Vec2> stack[kStack];
  static_assert(sizeof(NoInit<Vec2>) == sizeof(Vec2));
  std::vector<Vec2> heap(n > kStack ? n : 0);
  Vec2* u = n > kStack ? heap.data() : &stack[0].value;
  sampler_.get_2d_unordered_set(element, dimension, u);  // W is a sum: the order of rays is free
  // Plain sums: values lie in [0, 1], so sum and sum of squares in double lose nothing.
  // (Tried for the rays of one point: Embree's 8-wide packets, 25% slower; rtcIntersect1M
  // streams, 45% slower. Single rays it is; many points at once: estimate_many.)
  double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
  const Vec3 origin = offset_origin(p, ng);  // every traced direction is on the side of ng
  // Any-hit queries for step rho only where every occluder is opaque and diffuse.
  const bool step = falloff_.is_step() && !any_special_;
  uint32_t traced = 0;
  constexpr uint32_t kBatch = 16;
  NoInit<Vec3> dirs[kBatch];
  static_assert(sizeof(NoInit<Vec3>) == sizeof(Vec3));
  NoInit<Rgb> reflectivity[kBatch];
  float distance[kBatch], rho[kBatch];
  Outcome outcome[kBatch];
  for (uint32_t first = 0; first < n; first += kBatch) {
    const uint32_t count = std::min(kBatch, n - first);
    // Directions first; then the rays; then rho for the whole batch; then the sums.
    hemisphere_directions(frame, u + first, count, &dirs[0].value);
    for (uint32_t k = 0; k < count; ++k) {
      distance[k] = dmax_;
      outcome[k] = kBlocked;
      if (!(dot(dirs[k].value, ng) > 0)) continue;  // below the geometric surface: blocked by itself
      const Ray ray{origin, dirs[k].value, dmax_};
      ++traced;
      if (step) {
        outcome[k] = scene_.occluded(ray) ? kBlocked : kOpen;
        continue;
      }
      Hit hit;
      const bool found = scene_.intersect(ray, &hit);
      outcome[k] = classify(ray, found, hit, element, first + k, dimension, traced, distance[k], reflectivity[k].value);
    }
    if (!step) falloff_.evaluate(distance, count, dmax_, rho);
    for (uint32_t k = 0; k < count; ++k)
      accumulate(value(outcome[k], step ? 0.0f : rho[k], reflectivity[k].value), sum, sum2);
  }
  return ObscuranceEstimate::from_sums(sum, sum2, n, traced);
}

void ObscuranceEstimator::estimate_many(const ObscuranceQuery* queries, size_t count, uint32_t dimension,
                                        ObscuranceEstimate* out, ObscuranceScratch& s) const {
  const uint32_t n = sampler_.count();
  const bool step = falloff_.is_step() && !any_special_;
  // Rays per Embree call: enough to amortise the call and fill its stream packets, few enough
  // that the scratch stays in the L2 cache.
  constexpr size_t kStreamRays = 1024;
  s.u.resize(n);
  s.directions.resize(n);
  if (step) s.dx.resize(n), s.dy.resize(n), s.dz.resize(n);
  for (size_t q0 = 0; q0 < count;) {
    // Generate the rays of as many points as fit (at least one), in sample order per point. Step
    // rho asks only whether anything is hit: its rays go to an occlusion stream (Embree's ray
    // packets), tagged with their index here.
    s.stream.clear();
    s.occlusion.clear();
    s.sample.clear();
    s.first_ray.clear();
    s.traced.clear();
    uint32_t rays = 0;
    size_t q1 = q0;
    for (; q1 < count && (q1 == q0 || rays + n <= kStreamRays); ++q1) {
      const ObscuranceQuery& q = queries[q1];
      const Frame frame(q.ns);
      sampler_.get_2d_unordered_set(q.element, dimension, s.u.data());
      const Vec3 origin = offset_origin(q.p, q.ng);
      s.first_ray.push_back(rays);
      if (step) {
        // The same directions as hemisphere_directions', one coordinate per array (faster).
        cosine_directions(frame, s.u.data(), n, s.dx.data(), s.dy.data(), s.dz.data());
        for (uint32_t k = 0; k < n; ++k) {
          const Vec3 dir(s.dx[k], s.dy[k], s.dz[k]);
          if (dot(dir, q.ng) > 0) s.occlusion.push(Ray{origin, dir, dmax_}, rays++);  // else blocked by itself: 0
        }
        s.traced.push_back(rays - s.first_ray.back());
        continue;
      }
      hemisphere_directions(frame, s.u.data(), n, s.directions.data());
      for (uint32_t k = 0; k < n; ++k) {
        if (!(dot(s.directions[k], q.ng) > 0)) continue;  // blocked by the surface itself: adds 0
        s.stream.push(Ray{origin, s.directions[k], dmax_});
        ++rays;
        if (any_special_) s.sample.push_back(k);  // only `follow` needs the sample index
      }
      s.traced.push_back(rays - s.first_ray.back());
    }
    s.first_ray.push_back(rays);
    s.outcome.resize(rays);
    s.distance.resize(rays);
    s.rho.resize(rays);
    s.reflectivity.resize(rays);
    if (step) {
      scene_.occluded(s.occlusion);
      s.occlusion.for_each([&](uint32_t j, bool occluded) { s.outcome[j] = occluded ? kBlocked : kOpen; });
    } else {
      scene_.intersect(s.stream);
      if (!any_special_) {
        // Every hit is diffuse: the outcome is Embree's answer, without a call per ray.
        for (size_t j = 0; j < rays; ++j) {
          Hit hit;
          const bool found = s.stream.hit(j, &hit);
          s.outcome[j] = found ? kHit : kOpen;
          s.distance[j] = found ? hit.t : dmax_;
          if (found && color_bleeding_) s.reflectivity[j] = reflectivity_at(s.stream.ray(j, dmax_), hit);
        }
      } else {
        for (size_t g = 0; g < q1 - q0; ++g) {
          for (uint32_t j = s.first_ray[g]; j < s.first_ray[g + 1]; ++j) {
            Hit hit;
            const bool found = s.stream.hit(j, &hit);
            s.distance[j] = dmax_;
            s.outcome[j] = classify(s.stream.ray(j, dmax_), found, hit, queries[q0 + g].element, s.sample[j], dimension,
                                    s.traced[g], s.distance[j], s.reflectivity[j]);
          }
        }
      }
      falloff_.evaluate(s.distance.data(), static_cast<uint32_t>(rays), dmax_, s.rho.data());
    }
    for (size_t g = 0; g < q1 - q0; ++g) {
      double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
      if (color_bleeding_) {
        for (uint32_t j = s.first_ray[g]; j < s.first_ray[g + 1]; ++j)
          accumulate(value(static_cast<Outcome>(s.outcome[j]), s.rho[j], s.reflectivity[j]), sum, sum2);
      } else {
        // Grey values: one channel summed, the same operations as each of the three.
        for (uint32_t j = s.first_ray[g]; j < s.first_ray[g + 1]; ++j) {
          const float v = value(static_cast<Outcome>(s.outcome[j]), s.rho[j], s.reflectivity[j]).r;
          sum[0] += v;
          sum2[0] += double(v) * v;
        }
        sum[1] = sum[2] = sum[0];
        sum2[1] = sum2[2] = sum2[0];
      }
      out[q0 + g] = ObscuranceEstimate::from_sums(sum, sum2, n, s.traced[g]);
    }
    q0 = q1;
  }
}

}  // namespace obscura
