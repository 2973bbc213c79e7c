// Paths shot from the lights (dissertation 4.6), and the virtual point lights of the important
// secondary reflectors (4.4). K light paths leave the emitters (area lights by power, point lights
// uniformly, directional lights from a disk covering the scene) and bounce by their lobes with
// Russian roulette. Every hit Q is an arrival of the path's power P (flux / pi), handed to a
// PhotonSink: render/ambient_field.h turns the arrivals after the first bounce into the light-shot
// and local ambient terms. The shooter itself tallies Rave as the light sees it, S / E with
// E = sum P (incident) and S = sum P R(Q) (reflected diffusely), over every hit and over the second
// and later hits (the ambient term beside --expand-direct's VPLs, which carry the first bounce).
// The first hits of the first `vpl_count` paths (those that hit something) become virtual point
// lights: the direct light that surface received, re-emitted diffusely (power P R(Q) / vpl_count).
// Paths are shot in parallel chunks of fixed size and merged in path order, so every result is the
// same on any thread count.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <vector>

#include "accel/ray_scene.h"
#include "render/light_set.h"

namespace obscura {

struct VirtualPointLight {
  Vec3 position, normal;  // normal: the lit side
  Rgb power;              // flux / pi leaving the point: radiance x area of a Lambertian patch
};

// A light path arriving at a surface.
struct PhotonArrival {
  Vec3 position, normal;  // normal: geometric, on the side the light arrived from
  Rgb power;              // flux / pi arriving, before the surface reflects any of it
  uint32_t path;          // index of the path (0 .. paths - 1)
  uint32_t bounce;        // 1: straight from a light; 2 and later: light that some surface reflected
};

// Receives the arrivals in path order, a batch at a time, on the calling thread.
using PhotonSink = std::function<void(const PhotonArrival* arrivals, size_t count)>;

struct LightShotAmbient {
  Rgb average_reflectivity;        // Rave as seen by the light, every hit
  Rgb later_average_reflectivity;  // the same over the second and later hits
  uint32_t paths = 0;
  uint64_t hits = 0, rays = 0;
  double seconds = 0;
  std::vector<VirtualPointLight> vpls;
  bool valid() const { return hits > 0; }
};

// Deterministic for a given seed on any thread count. `paths` >= 1. `sink` may be empty.
LightShotAmbient shoot_from_lights(const RayScene& scene, uint32_t paths, uint64_t seed, uint32_t vpl_count,
                                   const PhotonSink& sink = {});

// Rave (every hit, later hits), paths, hits, rays, seconds and the VPL count.
nlohmann::json to_json(const LightShotAmbient& shot);

}  // namespace obscura
