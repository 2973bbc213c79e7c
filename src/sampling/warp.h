// Maps from [0,1)^2 to directions and positions. Each preserves stratification: neighbouring
// inputs give neighbouring outputs, so well-spread point sets stay well spread.
#pragma once

#include "core/vec.h"

namespace obscura {

// Dissertation eq 4.7: phi = 2 pi u.x, theta = arcsin sqrt(u.y). Local frame, z = normal.
// Density cos(theta) / pi per solid angle; z > 0 for every u in [0,1)^2.
Vec3 cosine_hemisphere(Vec2 u);
float cosine_hemisphere_pdf(float cos_theta);  // 0 below the horizon

// Uniform on the unit sphere, density 1 / (4 pi): z = 1 - 2 u.x, phi = 2 pi u.y.
Vec3 uniform_sphere(Vec2 u);
float uniform_sphere_pdf();

// Area-uniform barycentrics (b1, b2) of vertices 1 and 2 (vertex 0 gets 1 - b1 - b2), by the
// low-distortion square-to-triangle map of Heitz (2019), which keeps grid cells compact.
Vec2 uniform_triangle(Vec2 u);

}  // namespace obscura
