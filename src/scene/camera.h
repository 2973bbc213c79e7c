// Pinhole camera placed by eye, target and up vector.
#pragma once

#include "core/vec.h"

namespace obscura {

struct Camera {
  Vec3 position{0, 0, 5};
  Vec3 look_at{0, 0, 0};
  Vec3 up{0, 1, 0};
  float fov_degrees = 40.0f;  // full field of view across the shorter image side
};

}  // namespace obscura
