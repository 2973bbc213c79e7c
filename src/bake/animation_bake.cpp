#include "bake/animation_bake.h"

#include <chrono>

#include "accel/ray_scene.h"
#include "core/error.h"
#include "render/ambient_term.h"
#include "scene/scene_at_frame.h"

namespace obscura {

ObscuranceSettings frozen_ambient_settings(const EmbreeDevice& device, const Scene& scene,
                                           const ObscuranceSettings& obscurance, const RenderSettings& render,
                                           AmbientTerm* ambient) {
  const Scene first = scene.animation ? scene_at_frame(scene, scene.animation->first_frame) : scene;
  const RayScene rays(device, first);
  std::optional<LightShotAmbient> shot;
  ObscuranceSettings measure = obscurance;
  measure.expand_direct = false;  // the VPLs are refused later, by name; here only Rave and IA matter
  *ambient = resolve_ambient(rays, measure, render.seed, &shot);
  ObscuranceSettings out = obscurance;
  out.average_reflectivity = ambient->average_reflectivity;
  out.ambient_intensity = ambient->ambient_intensity;
  return out;
}

void bake_animation(const EmbreeDevice& device, const Scene& scene, int first, int last, const BakeSettings& bake,
                    const ObscuranceSettings& obscurance, const RenderSettings& render,
                    const std::function<void(const AnimationBakeFrame&)>& sink, Progress* progress) {
  if (!scene.animation) throw InputError(scene.source, "", "has no animation");
  const Animation& animation = *scene.animation;
  std::vector<MovableObject> movable;
  for (size_t o = 0; o < scene.objects.size(); ++o)
    if (animation.moves(o)) movable.push_back({uint32_t(o), animation.object_motion(o, first)});
  using clock = std::chrono::steady_clock;
  auto start = clock::now();
  MovingObjectBake moving(device, scene, bake, obscurance, render, movable);
  MovingObjectUpdate initial;
  initial.recomputed.resize(moving.elements().elements.size());
  for (size_t i = 0; i < initial.recomputed.size(); ++i) initial.recomputed[i] = uint32_t(i);
  initial.changed = initial.recomputed;
  initial.rays = moving.initial_rays();
  for (const MovableObject& m : movable) initial.moved.push_back(m.object);
  if (progress) progress->total = uint64_t(last - first + 1), progress->done = 0;
  for (int frame = first; frame <= last; ++frame) {
    if (progress && progress->cancel) throw Cancelled();
    MovingObjectUpdate update;
    if (frame > first) {
      start = clock::now();
      for (const MovableObject& m : movable) moving.move(m.object, animation.object_motion(m.object, frame));
      update = moving.update();
    }
    const double seconds = std::chrono::duration<double>(clock::now() - start).count();
    const MovingObjectUpdate& u = frame > first ? update : initial;
    const Scene posed = scene_at_frame(scene, frame);
    sink({frame, posed, moving, u, seconds, u.rays});
    if (progress) progress->done += 1, progress->rays += u.rays;
  }
}

}  // namespace obscura
