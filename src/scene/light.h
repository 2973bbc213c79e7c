// Lights that are not geometry. Area lights are emissive triangles of the scene's meshes.
#pragma once

#include <string>

#include "core/rgb.h"
#include "core/vec.h"

namespace obscura {

struct PointLight {
  Vec3 position;
  Rgb intensity;  // radiant intensity, W/sr
  std::string name;  // for animation tracks and messages; may be empty
};

struct DirectionalLight {
  Vec3 direction{0, -1, 0};  // the direction the light travels (unit)
  Rgb irradiance;            // W/m^2 on a surface facing the light
  std::string name;          // for animation tracks and messages; may be empty
};

}  // namespace obscura
