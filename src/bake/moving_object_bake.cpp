#include "bake/moving_object_bake.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include "bake/bake_scene.h"
#include "core/error.h"
#include "render/render_job.h"

namespace obscura {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

void refuse_unsupported(const Scene& scene, const BakeSettings& bake, const ObscuranceSettings& obscurance) {
  if (bake.target == BakeTarget::Atlas)
    throw InputError(scene.source, "target", "moving objects are baked per vertex or per patch, not into an atlas");
  if (bake.sparse) throw InputError(scene.source, "sparse", "sparse sampling is for atlases, not for moving objects");
  const bool measured = (obscurance.ambient == "lightshot" || obscurance.ambient == "local") && !obscurance.ambient_intensity;
  if (measured)
    throw InputError(scene.source, "ambient",
                     "the '" + obscurance.ambient + "' ambient term is shot from the lights over every object's place, "
                     "so any move changes it everywhere: use 'analytic' or give ambient_intensity");
  if (obscurance.expand_direct)
    throw InputError(scene.source, "expand_direct",
                     "virtual point lights light at any distance, so any move changes them everywhere: not with moving objects");
}

// Whether some obscurance path turns at a surface (a mirror or glass lobe, followed unless the
// policy is ambient): then an element can reach what lies behind its own plane.
bool paths_turn(const Scene& scene, const NonDiffuseSettings& nondiffuse) {
  if (nondiffuse.policy == NonDiffusePolicy::kAmbient) return false;
  for (const SceneObject& o : scene.objects) {
    const LobeFractions f = scene.materials[o.material].lobe_fractions();
    if (f.specular > 0 || f.transparent > 0) return true;
  }
  return false;
}

// A bound on how much `t` stretches lengths (the Frobenius norm of its linear part).
float stretch(const Transform& t) {
  float s = 0;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) s += t.at(r, c) * t.at(r, c);
  return std::sqrt(s);
}

bool same_bits(const Rgb& a, const Rgb& b) { return std::memcmp(&a, &b, sizeof(Rgb)) == 0; }

}  // namespace

MovingObjectBake::MovingObjectBake(const EmbreeDevice& device, const Scene& scene, const BakeSettings& bake_in,
                                   const ObscuranceSettings& obscurance_in, const RenderSettings& render,
                                   const std::vector<MovableObject>& movable, StaticLayout layout)
    : scene_(scene), render_(render) {
  BakeSettings bake = bake_in;
  ObscuranceSettings obscurance = obscurance_in;
  validate(obscurance);
  validate(render);
  refuse_unsupported(scene, bake, obscurance);
  // Frozen from the rest scene: a moved object must not change dmax or the patches.
  resolve_bake_defaults(scene, bake);
  validate(bake);
  dmax_ = obscurance.dmax ? *obscurance.dmax : default_dmax(scene.bounds());
  obscurance.dmax = dmax_;
  const NonDiffuseSettings nondiffuse = nondiffuse_settings(obscurance);
  // How far a path reaches (obscurance/estimator.cpp, follow()): with reflect-sum the segments
  // share one dmax (each traced with tmax = dmax - the length so far); with reflect-distance each
  // of up to max_events segments (the first ray and one per followed event) may be dmax long;
  // ambient follows nothing, and translucent hits end the path.
  const bool turns = paths_turn(scene, nondiffuse);
  reach_ = turns && nondiffuse.policy == NonDiffusePolicy::kReflectDistance ? dmax_ * float(nondiffuse.max_events) : dmax_;
  hemisphere_pruning_ = !turns;

  movable_slot_.assign(scene.objects.size(), -1);
  RaySceneOptions options;
  options.static_layout = layout;
  for (const MovableObject& m : movable) {
    if (m.object >= scene.objects.size())
      throw InputError(scene.source, "movable", "object " + std::to_string(m.object) + " out of range");
    if (movable_slot_[m.object] >= 0)
      throw InputError(scene.source, "movable", "object '" + scene.objects[m.object].name + "' named twice");
    movable_slot_[m.object] = static_cast<int32_t>(movable_.size());
    movable_.push_back({m.object});
    options.dynamic_objects.push_back(m.object);
  }
  ray_scene_ = std::make_unique<RayScene>(device, scene, options);
  for (const MovableObject& m : movable) ray_scene_->set_transform(m.object, m.rest_to_world);
  ray_scene_->commit();

  elements_ = make_bake_elements(scene, bake, warnings_);
  const size_t n = elements_.elements.size();
  const auto object_end = [&](uint32_t object) {
    return object + 1 < elements_.first_of_object.size() ? elements_.first_of_object[object + 1] : n;
  };
  // The static objects' elements are gridded once; the movable ones keep rest copies.
  std::vector<uint32_t> fixed;
  std::vector<float> fixed_radius;
  for (uint32_t i = 0; i < n; ++i) {
    const BakeElement& e = elements_.elements[i];
    if (movable_slot_[e.object] >= 0) continue;
    fixed.push_back(i);
    fixed_radius.push_back(element_radius(scene.objects[e.object].mesh, e, elements_.target));
  }
  grid_ = ElementGrid(elements_.elements, std::move(fixed), std::move(fixed_radius));
  for (Movable& m : movable_) {
    m.first = elements_.first_of_object[m.object];
    m.last = object_end(m.object);
    m.rest.assign(elements_.elements.begin() + m.first, elements_.elements.begin() + m.last);
    for (const BakeElement& e : m.rest) m.rest_radius.push_back(element_radius(scene.objects[m.object].mesh, e, elements_.target));
    place_elements(m.object);
  }
  baker_ = std::make_unique<Baker>(*ray_scene_, elements_, bake, obscurance, render, ElementKeys::kObjectLocal);
  values_.resize(n, bake.ao);
  std::vector<uint32_t> all(n);
  for (uint32_t i = 0; i < n; ++i) all[i] = i;
  const auto start = Clock::now();
  initial_rays_ = this->bake(all);
  initial_seconds_ = seconds_since(start);
}

MovingObjectBake::~MovingObjectBake() = default;

void MovingObjectBake::place_elements(uint32_t object) {
  const Movable& m = movable_[movable_slot_[object]];
  const Transform& t = *ray_scene_->transform(object);
  for (size_t i = m.first; i < m.last; ++i) {
    const BakeElement& r = m.rest[i - m.first];
    BakeElement& e = elements_.elements[i];
    // The same functions as RayScene::surface and TriangleMesh::apply: positions by point(),
    // normals by normal(). Area stays the rest one (the patch ray budget is frozen).
    e.position = t.point(r.position);
    e.origin = t.point(r.origin);
    e.normal = t.normal(r.normal);
    e.geometric_normal = t.normal(r.geometric_normal);
  }
}

void MovingObjectBake::move(uint32_t object, const Transform& rest_to_world) {
  if (object >= movable_slot_.size() || movable_slot_[object] < 0) {
    const std::string name = object < scene_.objects.size() ? "'" + scene_.objects[object].name + "'" : std::to_string(object);
    throw InputError(scene_.source, "move", "object " + name + " was not named movable when the bake was built");
  }
  ray_scene_->set_transform(object, rest_to_world);  // checks the transform
  movable_[movable_slot_[object]].pending = true;
}

void MovingObjectBake::query_movable(const Bounds3& box, std::vector<uint32_t>& out) const {
  const float margin = 1e-4f * std::max(1.0f, std::max(length(box.lo), length(box.hi)));
  for (const Movable& m : movable_) {
    if (m.pending) continue;  // recomputed whole
    const float s = stretch(*ray_scene_->transform(m.object));
    for (size_t i = m.first; i < m.last; ++i) {
      const BakeElement& e = elements_.elements[i];
      if (element_reaches(e.origin, e.geometric_normal, m.rest_radius[i - m.first] * s, box, reach_, hemisphere_pruning_,
                          margin))
        out.push_back(static_cast<uint32_t>(i));
    }
  }
}

MovingObjectUpdate MovingObjectBake::update() {
  MovingObjectUpdate u;
  const auto start = Clock::now();
  std::vector<Bounds3> boxes;
  for (const Movable& m : movable_)
    if (m.pending) boxes.push_back(ray_scene_->object_bounds(m.object)), u.moved.push_back(m.object);
  if (u.moved.empty()) return u;
  std::sort(u.moved.begin(), u.moved.end());
  ray_scene_->commit();
  for (const Movable& m : movable_)
    if (m.pending) boxes.push_back(ray_scene_->object_bounds(m.object));
  std::vector<uint32_t>& todo = u.recomputed;
  for (Movable& m : movable_) {
    if (!m.pending) continue;
    place_elements(m.object);
    for (size_t i = m.first; i < m.last; ++i) todo.push_back(static_cast<uint32_t>(i));
  }
  // Old and new boxes of every moved object: the float margin covers ray origins pushed off their
  // surfaces (accel/ray_scene.cpp, offset_scale: ~1e-5 of the coordinates).
  for (const Bounds3& box : boxes) {
    const float margin = 1e-4f * std::max(1.0f, std::max(length(box.lo), length(box.hi)));
    grid_.query(elements_.elements, box, reach_, hemisphere_pruning_, margin, todo);
    query_movable(box, todo);
  }
  for (Movable& m : movable_) m.pending = false;
  std::sort(todo.begin(), todo.end());
  todo.erase(std::unique(todo.begin(), todo.end()), todo.end());
  u.query_seconds = seconds_since(start);

  const auto bake_start = Clock::now();
  std::vector<Rgb> before(todo.size());
  std::vector<float> ao_before(values_.ao.empty() ? 0 : todo.size());
  for (size_t k = 0; k < todo.size(); ++k) {
    before[k] = values_.obscurance[todo[k]];
    if (!ao_before.empty()) ao_before[k] = values_.ao[todo[k]];
  }
  u.rays = bake(todo);
  for (size_t k = 0; k < todo.size(); ++k) {
    const bool ao_same = ao_before.empty() || std::memcmp(&ao_before[k], &values_.ao[todo[k]], sizeof(float)) == 0;
    if (!same_bits(before[k], values_.obscurance[todo[k]]) || !ao_same) u.changed.push_back(todo[k]);
  }
  u.bake_seconds = seconds_since(bake_start);
  return u;
}

uint64_t MovingObjectBake::bake(const std::vector<uint32_t>& indices) {
  // Chunks of a few groups: small enough to spread a few thousand elements over the cores.
  constexpr size_t kChunk = 2 * Baker::kGroup;
  const size_t chunks = (indices.size() + kChunk - 1) / kChunk;
  std::vector<uint64_t> rays(chunks, 0);
  tbb::task_arena arena(render_.threads > 0 ? static_cast<int>(render_.threads) : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, chunks, 1), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t c = r.begin(); c < r.end(); ++c) {
        const size_t first = c * kChunk, count = std::min(kChunk, indices.size() - first);
        rays[c] = baker_->bake_indices(indices.data() + first, count, values_);
      }
    });
  });
  uint64_t total = 0;
  for (uint64_t r : rays) total += r;
  return total;
}

}  // namespace obscura
