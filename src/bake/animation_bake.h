// Bakes of an animated scene, frame by frame: a MovingObjectBake built at the first frame's pose
// and moved frame to frame, so each frame recomputes only the elements the moving objects can
// affect. `bake --animate` and `bake --frame N` both go through here, so frame N of the one is
// frame N of the other bit for bit (MovingObjectBake's guarantee).
//
// What frames share is frozen: dmax and the patch size come from the bounds over every frame
// (Scene::shared_bounds), and Rave and IA are measured once, at the animation's first frame, and
// given to every frame as overrides (a light-shot term measured per frame would change every
// element's W through Rave; see the README's "Animated bakes").
#pragma once

#include <functional>

#include "accel/embree_device.h"
#include "bake/bake_elements.h"
#include "bake/bake_settings.h"
#include "bake/baker.h"
#include "bake/moving_object_bake.h"
#include "core/progress.h"
#include "obscurance/ambient.h"
#include "render/settings.h"
#include "scene/scene.h"

namespace obscura {

// The ambient term every frame of an animated bake uses: resolve_ambient() on the scene at the
// animation's first frame with `obscurance`'s settings. Returns the settings with Rave and IA set
// to it (so no frame measures its own), and the term in `ambient`.
ObscuranceSettings frozen_ambient_settings(const EmbreeDevice& device, const Scene& scene,
                                           const ObscuranceSettings& obscurance, const RenderSettings& render,
                                           AmbientTerm* ambient);

struct AnimationBakeFrame {
  int frame = 0;
  const Scene& posed;              // scene_at_frame(scene, frame)
  const MovingObjectBake& bake;    // elements(), values(), ray_scene() at this frame
  const MovingObjectUpdate& update;  // what this frame recomputed (every element at the first)
  double seconds = 0;              // this frame's update (or, at the first frame, the whole bake)
  uint64_t rays = 0;
};

// Bakes frames first .. last (inclusive, inside the animation) of `scene` (its rest pose, with
// an animation) and calls `sink` after each, in frame order. `obscurance` as from
// frozen_ambient_settings(). Throws InputError for whatever MovingObjectBake refuses (the atlas
// target among them); Cancelled when progress->cancel is
// set between frames.
void bake_animation(const EmbreeDevice& device, const Scene& scene, int first, int last, const BakeSettings& bake,
                    const ObscuranceSettings& obscurance, const RenderSettings& render,
                    const std::function<void(const AnimationBakeFrame&)>& sink, Progress* progress);

}  // namespace obscura
