// The ambient term by shooting from the lights (dissertation 4.6), and the virtual point lights of
// the important secondary reflectors (4.4). K light paths leave the emitters (area lights by power,
// point lights uniformly, directional lights from a disk covering the scene) and bounce by their
// lobes with Russian roulette. At every hit Q the path's power P is tallied:
//   E = sum P (incident), S = sum P R(Q) (reflected diffusely), A_reached = area of the triangles
//   any path hit. Then Rave = S / E (the reflectivity the light actually sees), IA = E / (K A_reached)
//   with colour bleeding (as eq. 4.2: Phi / (A (1 - Rave)) when everything is reached) and
//   S / (K A_reached) without (as eq. 3.3). Light that leaves the scene or never reaches hidden
//   surfaces no longer inflates IA.
// The same tallies over the second and later hits only give the ambient term that remains when
// the first bounce is carried explicitly by the VPLs (--expand-direct): a first hit receives the
// direct light, whose reflection the VPLs re-emit, so counting it in IA too would count it twice.
// The first hits of the first `vpl_count` paths (those that hit something) become virtual point lights: the direct light that
// surface received, re-emitted diffusely (power P R(Q) / vpl_count, in flux / pi units).
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <vector>

#include "accel/ray_scene.h"
#include "render/light_set.h"

namespace obscura {

struct VirtualPointLight {
  Vec3 position, normal;  // normal: the lit side
  Rgb power;              // flux / pi leaving the point: radiance x area of a Lambertian patch
};

struct LightShotAmbient {
  Rgb average_reflectivity;  // Rave as seen by the light
  Rgb ambient_intensity;     // IA with colour bleeding
  Rgb ambient_intensity_no_color_bleeding;
  Rgb later_average_reflectivity;  // Rave, IA from the second and later hits (used with the VPLs)
  Rgb later_ambient_intensity;
  Rgb later_ambient_intensity_no_color_bleeding;
  double area_reached = 0, total_area = 0;
  uint32_t paths = 0;
  uint64_t hits = 0, rays = 0;
  double seconds = 0;
  std::vector<VirtualPointLight> vpls;
  bool valid() const { return hits > 0 && area_reached > 0; }
};

// Deterministic for a given seed (one thread). `paths` >= 1.
LightShotAmbient shoot_from_lights(const RayScene& scene, uint32_t paths, uint64_t seed, uint32_t vpl_count);

// Rave, IA (with and without colour bleeding), areas, paths, hits, rays, seconds and the VPL count.
nlohmann::json to_json(const LightShotAmbient& shot);

}  // namespace obscura
