// A camera that frames given bounds, for scenes that do not place one (bare mesh files).
#pragma once

#include "core/bounds.h"
#include "scene/camera.h"

namespace obscura {

// Looks at the centre of `bounds` from `direction` (towards the camera, need not be unit), far
// enough that the bounding sphere fits in `fov_degrees`; up is +y. Empty bounds give the default
// Camera.
Camera frame_bounds(const Bounds3& bounds, Vec3 direction = {1.0f, 0.6f, 1.4f}, float fov_degrees = 40.0f);

}  // namespace obscura
