// A picture of a bake's result as a game would show it: the baked W looked up where camera rays
// meet the surface (interpolated between vertices, flat per patch, bilinear in the lightmap), so
// a person can check it for blotches, leaks and seams.
#pragma once

#include "accel/ray_scene.h"
#include "bake/bake_elements.h"
#include "bake/baker.h"
#include "image/image.h"
#include "scene/camera.h"

namespace obscura {

// One layer "obscurance" (W, linear; black where nothing is hit). `lightmap` is
// lightmap_image()'s result for atlas bakes, ignored otherwise. 4 jittered samples per pixel.
Image render_bake_preview(const RayScene& scene, const Camera& camera, uint32_t width, uint32_t height,
                          const BakeElements& elements, const BakeValues& values, const Image* lightmap,
                          uint32_t threads);

// The value stored for surface point (object, triangle, b1, b2): what the preview shows and what
// tests compare against closed forms. Patch and vertex targets only.
Rgb baked_value_at(const BakeElements& elements, const BakeValues& values, const Scene& scene, uint32_t object,
                   uint32_t triangle, float b1, float b2);

// Bilinear lookup in a lightmap layer at uv (v up), clamped at the borders.
Rgb lightmap_lookup(const Image& lightmap, const std::string& layer, Vec2 uv);

}  // namespace obscura
