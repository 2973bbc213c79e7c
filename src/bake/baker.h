// Estimates the obscurance of bake elements: W (eq. 3.6 / 4.3) at a vertex or texel from one
// point, over a patch from points spread across it (the 4-D patch integral of 3.4.1), and the
// optional ambient occlusion from the same directions. A value depends only on the element's
// index, the seed and the settings, so any range can be (re)computed in any order or thread.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "accel/ray_scene.h"
#include "bake/bake_elements.h"
#include "bake/bake_settings.h"
#include "obscurance/ambient.h"
#include "obscurance/adaptive_estimator.h"
#include "obscurance/estimator.h"
#include "render/ambient_field.h"
#include "render/settings.h"

namespace obscura {

// The per-element store. Later passes (moving objects, a GPU pass) overwrite ranges of it.
struct BakeValues {
  std::vector<Rgb> obscurance;   // W per element
  std::vector<Rgb> std_error;    // standard error of W's estimate
  std::vector<float> ao;         // ambient occlusion (empty unless asked for)
  std::vector<uint32_t> rays;    // rays cast (patches: by area; atlas: plus the validity probe)
  std::vector<uint8_t> valid;    // 0: the element's rays mostly start inside geometry (atlas texels)
  // --ambient local: the local IA at each element (render/ambient_field.h), beside W so a game
  // can light with R x IA x W; empty otherwise (IA is then one value, in the summary).
  std::vector<Rgb> ambient;

  void resize(size_t n, bool with_ao);
  size_t size() const { return obscurance.size(); }
};

// What seeds an element's sampler: its index in the bake (`obscura bake`), or (object, index within
// the object), so that elements keep their seeds whatever else the scene or the bake holds
// (bake/moving_object_bake.h).
enum class ElementKeys { kIndex, kObjectLocal };

class Baker {
 public:
  // `obscurance` and `render` give dmax, rho, colour bleeding, the ambient term, sampler and seed.
  // Elements of the ray scene's dynamic objects must already be placed (world positions and
  // normals); patches of such objects take their points from the rest mesh moved by the
  // object's transform.
  Baker(const RayScene& scene, const BakeElements& elements, const BakeSettings& bake,
        const ObscuranceSettings& obscurance, const RenderSettings& render, ElementKeys keys = ElementKeys::kIndex);
  ~Baker();

  size_t element_count() const { return elements_.elements.size(); }
  float dmax() const { return dmax_; }
  const AmbientTerm& ambient() const { return ambient_; }
  // The measured ambient field (--ambient lightshot/local), else null.
  const AmbientField* ambient_field() const { return field_.get(); }
  // With --ambient local, fills values.ambient with the local IA at every element (no rays).
  void fill_ambient(BakeValues& values) const;
  bool has_ao() const { return bake_.ao; }

  // Bakes elements [first, last) into `values` (already resized). Disjoint ranges may run on
  // different threads. Returns the rays traced, or stops early (leaving the rest untouched) and
  // returns with `*stopped` set when `cancel` becomes true.
  uint64_t bake_range(size_t first, size_t last, BakeValues& values, const std::atomic<bool>* cancel,
                      bool* stopped) const;
  // The same for the elements `indices[0 .. count)`, in groups of kGroup taken in list order:
  // each element's values are those bake_range gives it (bit for bit where the ray scene traces
  // streams ray by ray: every scene with dynamic objects, all but tiny flat ones). Thread-safe
  // for disjoint lists.
  uint64_t bake_indices(const uint32_t* indices, size_t count, BakeValues& values) const;
  static constexpr size_t kGroup = 64;

  // Vertex and texel targets: W at elements `indices[0 .. count)` from their one point each (the
  // values bake_range gives them), their rays traced as one stream.
  void estimate_points(const uint32_t* indices, size_t count, ObscuranceEstimate* out) const;
  // Atlas target: whether texel `index` starts inside geometry (bake_range's validity probe):
  // every probe ray meets the back of an opaque surface (cut-out cards are seen through). Adds
  // the probe's rays to `*rays`.
  bool starts_inside(size_t index, uint32_t* rays) const;

 private:
  // W over patch `index` from `rays` origins spread over it; `ao` (when not null) receives the
  // ambient occlusion of the same rays.
  ObscuranceEstimate estimate_patch(size_t index, uint32_t rays, float* ao) const;
  // What one group of bake_range or bake_indices reuses.
  struct GroupScratch {
    ObscuranceScratch scratch;
    std::vector<ObscuranceQuery> queries;
    std::vector<ObscuranceEstimate> w_group, ao_group;
    std::vector<size_t> slot;
  };
  uint64_t bake_group(const uint32_t* indices, size_t count, BakeValues& values, GroupScratch& scratch) const;
  // The sampler key of element `index` (keys_).
  uint64_t key(size_t index) const;

  const RayScene& scene_;
  ElementKeys keys_;
  const BakeElements& elements_;
  BakeSettings bake_;
  float dmax_;
  std::shared_ptr<const AmbientField> field_;
  AmbientTerm ambient_;
  bool ao_from_w_;  // step rho without colour: W already is the ambient occlusion
  std::unique_ptr<Sampler> sampler_;
  std::unique_ptr<Falloff> falloff_, step_;
  std::unique_ptr<ObscuranceEstimator> estimator_, ao_estimator_;
  std::unique_ptr<AdaptiveObscuranceEstimator> adaptive_, ao_adaptive_;  // with a target error
  std::vector<uint32_t> patch_rays_;
  std::vector<std::vector<Vec3>> normals_;  // per object shading normals (patches), empty: flat
};

}  // namespace obscura
