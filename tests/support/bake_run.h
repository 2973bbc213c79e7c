// One bake in memory, as the bake command runs it: elements from the settings, the Baker over an
// Embree scene, run_bake over every element. For tests that check baked values.
#pragma once

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "bake/bake_elements.h"
#include "bake/bake_job.h"
#include "bake/baker.h"
#include "core/progress.h"
#include "scene/scene.h"

namespace obscura::testing {

struct Baked {
  BakeElements elements;
  BakeValues values;
  BakeRunStats stats;
};

// `job` runs on `render.threads` threads (0: all cores).
inline Baked bake(const Scene& scene, const BakeSettings& settings, const ObscuranceSettings& obscurance = {},
                  const RenderSettings& render = {}, BakeJobOptions job = {}, Progress* progress = nullptr) {
  EmbreeDevice device;
  const RayScene rs(device, scene);
  Warnings warnings;
  Baked out;
  out.elements = make_bake_elements(scene, settings, warnings);
  const Baker baker(rs, out.elements, settings, obscurance, render);
  job.threads = render.threads;
  out.stats = run_bake(baker, out.values, job, progress);
  return out;
}

}  // namespace obscura::testing
