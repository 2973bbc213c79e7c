// Rays traced, by kind, for the stats line and --stats-json.
#pragma once

#include <cstdint>

#include <nlohmann/json.hpp>

namespace obscura {

struct RayCounts {
  uint64_t camera = 0;      // primary rays
  uint64_t shadow = 0;      // direct-light visibility
  uint64_t obscurance = 0;  // dmax-limited obscurance / AO rays
  uint64_t specular = 0;    // mirror and glass continuation rays (obscurance integrator)
  uint64_t bounce = 0;      // path-tracer continuation rays

  uint64_t total() const { return camera + shadow + obscurance + specular + bounce; }
  RayCounts& operator+=(const RayCounts& o) {
    camera += o.camera;
    shadow += o.shadow;
    obscurance += o.obscurance;
    specular += o.specular;
    bounce += o.bounce;
    return *this;
  }
  nlohmann::json to_json() const {
    return {{"camera", camera}, {"shadow", shadow}, {"obscurance", obscurance},
            {"specular", specular}, {"bounce", bounce}, {"total", total()}};
  }
};

}  // namespace obscura
