// Every light of a scene in the form direct lighting needs: emissive triangles chosen by power
// and sampled uniformly by area, plus point and directional lights.
#pragma once

#include <optional>
#include <vector>

#include "accel/ray_scene.h"
#include "render/ray_counts.h"
#include "sampling/distribution.h"

namespace obscura {

struct EmissiveTriangle {
  Vec3 p0, e1, e2;  // p0 + b1 e1 + b2 e2
  Vec3 normal;      // unit, the emitting (front) side
  float area;
  Rgb emission;
};

struct LightPointSample {
  Vec3 point, normal;
  Rgb emission;
  float pdf_area;  // selection probability / triangle area
};

// The answers of one shading point's shadow rays, kept between frames of a light animation (7.3):
// the point does not move, so a ray towards a light sample that did not move either is the same
// ray, and its answer is remembered instead of traced. One slot per light query: the area-light
// sample first, then each point light, then each directional light (LightSet::memo_slots()).
struct ShadowMemoSlot {
  Vec3 target;        // the light point, or the direction to a directional light
  uint8_t state = 0;  // 0 nothing remembered, 1 visible, 2 occluded
};

class LightSet {
 public:
  explicit LightSet(const RayScene& scene);

  bool has_area_lights() const { return !triangles_.empty(); }
  LightPointSample sample_area(float u_select, Vec2 u_point) const;
  // Area-measure pdf with which sample_area picks a point on triangle `triangle` of `object`
  // (0 if it is not emissive): used to weight BSDF-sampled hits of emitters (MIS).
  float pdf_area(uint32_t object, uint32_t triangle) const;

  // Radiance reflected towards the viewer by a Lambertian lobe of reflectivity `r` around the
  // hemisphere normal `n` (geometric normal `ng` on the same side) at `p`: one shadow ray to a
  // sampled point on the area lights and one to each point and directional light.
  // `mis_bsdf` weights the area-light sample against cosine BSDF sampling with the power heuristic
  // (the path tracer does; the obscurance renderer samples lights only). `bsdf_pick` is the
  // probability with which the caller's BSDF sampling would have chosen this lobe.
  // With `memo` (memo_slots() slots of this point), rays towards targets a slot remembers are
  // answered from it (counts.shadow_remembered), others traced and remembered.
  Rgb direct_lambert(Vec3 p, Vec3 ng, Vec3 n, Rgb r, float u_select, Vec2 u_point, bool mis_bsdf, float bsdf_pick,
                     RayCounts& counts, ShadowMemoSlot* memo = nullptr) const;
  // The same for the glossy lobe (geometry/phong_lobe.h) of reflectance `ks` and `exponent`, seen
  // from `wo`; with `mis_bsdf` the area-light sample is weighted against the lobe's own sampling.
  Rgb direct_glossy(Vec3 p, Vec3 ng, Vec3 n, Vec3 wo, Rgb ks, float exponent, float u_select, Vec2 u_point,
                    bool mis_bsdf, RayCounts& counts, ShadowMemoSlot* memo = nullptr) const;
  // Shadow-memo slots per shading point: the same for every frame of an animation.
  size_t memo_slots() const;

 private:
  // One shadow ray per light as above, for any BRDF: brdf(wi) is f, bsdf_pdf(wi) the solid-angle
  // density of the caller's BSDF sampling (for MIS).
  template <typename Brdf, typename BsdfPdf>
  Rgb direct(Vec3 p, Vec3 ng, Vec3 n, const Brdf& brdf, const BsdfPdf& bsdf_pdf, float u_select, Vec2 u_point,
             bool mis_bsdf, RayCounts& counts, ShadowMemoSlot* memo) const;

  const RayScene& scene_;
  std::vector<EmissiveTriangle> triangles_;
  std::vector<int64_t> first_light_of_object_;  // -1 for objects that do not emit
  std::optional<Distribution1D> select_;        // by power; absent without area lights
};

// Power heuristic with exponent 2.
inline float power_heuristic(float a, float b) { return a * a / (a * a + b * b); }

}  // namespace obscura
