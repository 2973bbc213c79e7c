// Obscurances kept up to date around moving objects (dissertation 5.1, algorithms 1 and 2): the
// library API a game engine calls once per frame. Built once from a scene, a bake target (vertex
// or patch) and the objects that may move; move() records where an object goes, update() moves
// it in the ray scene (an Embree instance transform and a top-level commit) and recomputes only
// the elements whose obscurance can change: those from which a ray path can reach the object's
// old or new place (a grid query of the element positions against both world boxes grown by the
// reach of a path, pruned by each element's hemisphere), and the moved object's own elements.
//
// Every element's sampler is keyed by (object, index within the object) and every element is
// computed by the same Baker code from its current placement, so after any sequence of moves the
// values equal, bit for bit, those of a MovingObjectBake built with the objects already at their
// final transforms (tests/bake/moving_object_bake_test.cpp).
//
//   MovingObjectBake bake(device, scene, bake_settings, obscurance, render, {{ball, Transform()}});
//   for (each frame) {
//     bake.move(ball, ball_transform(frame));      // any number of objects
//     const MovingObjectUpdate u = bake.update();  // u.recomputed, u.changed
//     upload(bake.values().obscurance, u.changed);
//   }
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "bake/bake_elements.h"
#include "bake/bake_settings.h"
#include "bake/baker.h"
#include "bake/element_grid.h"
#include "core/transform.h"
#include "core/warnings.h"
#include "render/settings.h"

namespace obscura {

// An object that may move, and where it starts (rest pose -> world: the mesh as stored in Scene
// is its rest pose).
struct MovableObject {
  uint32_t object = 0;
  Transform rest_to_world;
};

struct MovingObjectUpdate {
  std::vector<uint32_t> moved;       // objects moved since the last update, ascending
  std::vector<uint32_t> recomputed;  // element indices recomputed, ascending
  std::vector<uint32_t> changed;     // of those, the ones whose W (or ao) bits changed
  uint64_t rays = 0;
  double query_seconds = 0;  // ray scene commit, placing the moved elements, the query
  double bake_seconds = 0;   // recomputing the elements
};

class MovingObjectBake {
 public:
  // Bakes every element at the given starting poses. `scene` must outlive this object. Refused
  // with an InputError naming the setting: the atlas target, sparse sampling, a light-shot ambient
  // term (`ambient` lightshot or local without an ambient_intensity override: it is measured from
  // every object's place) and expand_direct's VPLs (they light at any distance). dmax and the
  // patch size are frozen: given, or from the rest scene's bounds (never from moved ones).
  // `layout` places the static objects in the ray scene (accel/ray_scene.h): the values depend
  // on it in the last float bits, so a from-scratch reference must use the same.
  MovingObjectBake(const EmbreeDevice& device, const Scene& scene, const BakeSettings& bake,
                   const ObscuranceSettings& obscurance, const RenderSettings& render,
                   const std::vector<MovableObject>& movable, StaticLayout layout = StaticLayout::kOneBvh);
  ~MovingObjectBake();
  MovingObjectBake(const MovingObjectBake&) = delete;
  MovingObjectBake& operator=(const MovingObjectBake&) = delete;

  // Records `object`'s new place (rest -> world); nothing is traced until update(). Moving an
  // object twice before an update is one move, to the last place. Throws InputError for an object
  // not made movable or a transform that is not finite.
  void move(uint32_t object, const Transform& rest_to_world);
  // Applies every recorded move and recomputes the elements they can affect.
  MovingObjectUpdate update();

  // Every element's current value, indexed as elements().elements.
  const BakeValues& values() const { return values_; }
  // The elements at their current places (the movable objects' ones moved with them).
  const BakeElements& elements() const { return elements_; }
  const RayScene& ray_scene() const { return *ray_scene_; }
  float dmax() const { return dmax_; }
  // How far from an element a ray path can touch a surface: dmax, or with reflect-distance
  // through mirrors and glass (each segment up to dmax), max_events x dmax.
  float reach() const { return reach_; }
  // Whether an element whose hemisphere faces away from a box is skipped: only when no path can
  // turn round (no mirror or glass is followed).
  bool prunes_by_hemisphere() const { return hemisphere_pruning_; }
  uint64_t initial_rays() const { return initial_rays_; }
  double initial_seconds() const { return initial_seconds_; }  // the first bake of every element
  const Warnings& warnings() const { return warnings_; }

 private:
  // Places `object`'s elements at its committed transform, from their rest copies.
  void place_elements(uint32_t object);
  // Adds to `out` the elements of other movable objects that can reach `box` (brute force: they
  // are few).
  void query_movable(const Bounds3& box, std::vector<uint32_t>& out) const;
  // Recomputes `indices` (ascending) in parallel; returns the rays.
  uint64_t bake(const std::vector<uint32_t>& indices);

  const Scene& scene_;
  RenderSettings render_;
  Warnings warnings_;
  float dmax_ = 0, reach_ = 0;
  bool hemisphere_pruning_ = true;
  std::unique_ptr<RayScene> ray_scene_;
  BakeElements elements_;
  std::vector<int32_t> movable_slot_;   // per object: index into movable_, or -1
  struct Movable {
    uint32_t object;
    size_t first = 0, last = 0;  // its elements [first, last)
    std::vector<BakeElement> rest;   // its elements at the rest pose
    std::vector<float> rest_radius;  // per element: how far its ray origins spread about `origin`
    bool pending = false;
  };
  std::vector<Movable> movable_;
  ElementGrid grid_;  // the static objects' elements
  std::unique_ptr<Baker> baker_;
  BakeValues values_;
  uint64_t initial_rays_ = 0;
  double initial_seconds_ = 0;
};

}  // namespace obscura
