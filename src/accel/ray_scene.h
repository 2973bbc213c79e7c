// The immutable ray-tracing scene: Embree geometry plus the per-vertex data shading needs.
// Alpha-cut materials (leaf cards) are holes for every ray where their coverage is below the
// cutoff, by Embree intersection and occlusion filter functions on those objects only; blended
// ones (glTF BLEND) let each ray through with probability 1 - coverage.
//
// Objects named dynamic (RaySceneOptions) can move: each is its own Embree scene built once from
// its rest mesh (the mesh as stored in Scene) and placed by an instance, the static objects share
// one BVH instanced once, so a new pose is set_transform() plus a commit of the small top level.
// Without dynamic objects the scene is one flat BVH, exactly as before.
#pragma once

#include <embree3/rtcore.h>

#include <memory>
#include <vector>

#include "core/transform.h"

#include "accel/embree_device.h"
#include "accel/ray.h"
#include "accel/ray_stream.h"
#include "scene/scene.h"

namespace obscura {

namespace detail {
// Per alpha-cut object (Material::alpha_texture): what its Embree filter functions read to turn
// hits where the coverage is below the cutoff into holes, for closest and any-hit queries alike.
struct AlphaCut {
  const TriangleMesh* mesh;
  const Texture* alpha;  // null: the constant `factor` alone
  float factor;
  float cutoff;
  bool blend;     // stochastic coverage instead of the cutoff
  uint32_t object;
};
}  // namespace detail

// Where the static objects go when some objects are dynamic: all in one BVH (instanced once), or
// each in its own BVH and instance. On a room of four large grids the second traced 2.0-2.6x as
// fast as the first and 1.24-1.4x as fast as the flat scene (bench/RESULTS.md, issue 12); with
// many small overlapping objects a top level over all of them may lose instead.
enum class StaticLayout { kOneBvh, kPerObject };

struct RaySceneOptions {
  // Objects that may move (indices into Scene::objects): each gets its own BVH placed by an
  // instance. Empty: one flat BVH of everything (and `static_layout` is ignored).
  std::vector<uint32_t> dynamic_objects;
  StaticLayout static_layout = StaticLayout::kOneBvh;
};

class RayScene {
 public:
  // Compiles `scene`; keeps a reference to it (the scene must outlive this object). Throws
  // InputError for a dynamic object index out of range or named twice.
  RayScene(const EmbreeDevice& device, const Scene& scene, const RaySceneOptions& options = {});
  // A view of `geometry`'s BVH whose materials and lights are `lit`'s, for the frames of an
  // animation where only lights and emissions change (the BVH is not rebuilt). `lit` must hold
  // the same meshes (throws std::invalid_argument otherwise: positions compared exactly);
  // `geometry` must have no dynamic objects and outlive the view.
  RayScene(const RayScene& geometry, const Scene& lit);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  // Closest hit in (0, ray.tmax]. Thread-safe.
  bool intersect(const Ray& ray, Hit* hit) const;
  // True if anything lies in (0, ray.tmax]. Thread-safe.
  bool occluded(const Ray& ray) const;
  // The same two queries for every ray of `stream`, read back with stream.hit() / occluded().
  // Thread-safe (distinct streams). Tiny scenes go to Embree's packet streams (rtcIntersect1M),
  // others ray by ray in one tight loop: bench/ray_probe.cpp measured streams 7 % faster than
  // single rays on the 32-triangle Cornell box and 19-23 % slower at 740, 17k and 167k-1M
  // triangles, for obscurance rays. Coherent rays (`coherent`: the camera samples of a pixel,
  // pushed together) go to Embree's coherent packet streams on every scene: 3.5x single rays
  // (bench/ao_probe.cpp). Single rays answer exactly as intersect(ray); streams can differ in the
  // last bits of t and, rarely, for a ray starting within float precision of another surface, on
  // the hit.
  void intersect(RayStream& stream, bool coherent = false) const;
  void occluded(RayStream& stream) const;
  static constexpr size_t kPacketStreamTriangles = 256;
  // Any hit for every ray of `stream`, read back with stream.for_each(). Thread-safe (distinct
  // streams). Embree's rtcOccluded16 where the CPU has 16-wide packets, else its packet stream.
  void occluded(OcclusionStream& stream) const;

  // World-space position and normals of a hit (for dynamic objects, the rest-space surface moved
  // by the object's transform: positions by Transform::point, normals by Transform::normal).
  SurfacePoint surface(const Ray& ray, const Hit& hit) const;

  // Moving objects. set_transform places dynamic object `object` (rest -> world) from the next
  // commit() on; commit() applies every pending transform (instance updates and one top-level
  // rebuild, which depends only on the current transforms, never on earlier ones) and updates
  // bounds(). Neither is thread-safe against queries. set_transform throws InputError for an
  // object that is not dynamic or a transform that is not finite.
  void set_transform(uint32_t object, const Transform& rest_to_world);
  void commit();
  bool is_dynamic(uint32_t object) const { return object < dynamic_slot_.size() && dynamic_slot_[object] >= 0; }
  bool has_dynamic_objects() const { return !dynamic_.empty(); }
  // The committed transform of a dynamic object; null for a static one (its mesh is in place).
  const Transform* transform(uint32_t object) const {
    return is_dynamic(object) ? &dynamic_[dynamic_slot_[object]].transform : nullptr;
  }
  // World bounds of one object at its committed pose (its rest vertices moved by the transform).
  Bounds3 object_bounds(uint32_t object) const;

  const Scene& scene() const { return scene_; }
  const Material& material(uint32_t index) const { return scene_.materials[index]; }
  Bounds3 bounds() const { return bounds_; }
  double build_seconds() const { return build_seconds_; }
  // The Embree scene itself, for tools that time Embree alone on the very BVH obscura traces
  // (bench/ao_probe.cpp).
  RTCScene embree_scene() const { return handle_; }

 private:
  const Scene& scene_;
  RTCScene handle_ = nullptr;
  Bounds3 bounds_;
  double build_seconds_ = 0;
  bool packet_streams_ = false;  // see intersect(RayStream&)
  bool native_packets16_ = false;  // rtcOccluded16 runs natively (AVX-512)
  std::vector<detail::AlphaCut> alpha_cuts_;  // one per alpha-cut object
  // With dynamic objects: the static objects' scene (instanced once, identity) and per dynamic
  // object its own scene and instance.
  struct Dynamic {
    uint32_t object;
    RTCScene scene = nullptr;
    RTCGeometry instance = nullptr;
    Transform transform, pending;
    Bounds3 bounds;  // world, at `transform`
    bool dirty = false;
  };
  RTCScene static_scene_ = nullptr;        // StaticLayout::kOneBvh
  std::vector<RTCScene> static_scenes_;    // StaticLayout::kPerObject
  Bounds3 static_bounds_;
  std::vector<Dynamic> dynamic_;
  std::vector<int32_t> dynamic_slot_;  // per object: index into dynamic_, or -1
  const EmbreeDevice* device_ = nullptr;
};


// Inline: these sit in the innermost loops, where a call into another object file shows.
inline bool RayScene::intersect(const Ray& ray, Hit* hit) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  detail::fill_ray_hit(ray, rh);
  rtcIntersect1(handle_, &context, &rh);
  return detail::read_hit(rh, hit);
}

inline bool RayScene::occluded(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay r;
  detail::fill_ray(ray, r);
  rtcOccluded1(handle_, &context, &r);
  return r.tfar < 0.0f;  // Embree sets tfar to -inf on a hit
}

// A ray leaving surface point `p` (geometric normal `ng`) in direction `dir`, with its origin
// pushed off the surface to the side `dir` goes, by an amount that scales with the coordinates'
// magnitude (float spacing), so the ray cannot re-hit the triangle it starts on.
Ray spawn_ray(Vec3 p, Vec3 ng, Vec3 dir, float tmax = std::numeric_limits<float>::infinity());
// The origin spawn_ray uses for directions on the side `ng` points to: for many rays leaving
// one point, compute it once.
Vec3 offset_origin(Vec3 p, Vec3 ng);
// A ray from `p` towards `target` that stops just short of it (shadow rays).
Ray spawn_ray_to(Vec3 p, Vec3 ng, Vec3 target);

}  // namespace obscura
