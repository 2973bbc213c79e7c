// The light-independent half of camera samples traced by the obscurance integrator: where each
// sample's path went (its first hit, then the mirror and glass bounces it followed) and, per hit,
// the diffuse sides it shades with their obscurance W. Lighting them (direct light, IA, emission)
// gives the sample's AOVs (ObscuranceIntegrator::shade_many). Obscurances decouple the two
// (dissertation 7.3): with the camera and the geometry still, one recording serves every frame of
// a light animation, and each frame costs its shadow rays only.
#pragma once

#include <cstdint>
#include <vector>

#include "core/rgb.h"
#include "core/vec.h"

namespace obscura {

// A diffuse side of a hit (reflection, or diffuse transmission from behind).
struct RecordedSide {
  enum Kind : uint8_t { kObscurance, kInner };
  Vec3 position, ng, ns;  // normals turned to the side
  Rgb r;                  // the lobe direct light is reflected by (black: no direct light)
  Rgb r_ambient;          // what multiplies IA W
  Rgb w;                  // W; for kInner the inner obscurance g of eq. 6.1 in every channel
  Vec2 u_light;           // the pixel sampler's light-point and light-choice numbers, drawn once
  float u_select = 0;
  uint8_t side = 0;       // 0 front (reflection), 1 back (transmission)
  Kind kind = kObscurance;
};

// A hit of the path, in depth order.
struct RecordedHit {
  Rgb throughput;        // of the path up to this hit
  uint32_t material = 0;
  uint32_t first_side = 0;  // into RecordedPaths::sides
  uint16_t side_count = 0;
  uint8_t depth = 0;
  bool front_face = false;  // emitters emit from the front
};

// Samples one after another: sample i's hits are hits[first_hit[i] .. first_hit[i + 1]).
struct RecordedPaths {
  std::vector<RecordedHit> hits;
  std::vector<RecordedSide> sides;
  std::vector<uint32_t> first_hit{0};

  size_t sample_count() const { return first_hit.size() - 1; }
  void clear() {
    hits.clear();
    sides.clear();
    first_hit.assign(1, 0);
  }
  size_t bytes() const {
    return hits.capacity() * sizeof(RecordedHit) + sides.capacity() * sizeof(RecordedSide) +
           first_hit.capacity() * sizeof(uint32_t);
  }
};

}  // namespace obscura
