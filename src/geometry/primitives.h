// Analytic shapes as triangle meshes: quads, boxes and UV spheres, for built-in scenes, scene files
// and tests. All meshes wind counter-clockwise seen from the front (the side the normals face).
#pragma once

#include <vector>

#include "core/vec.h"
#include "geometry/triangle_mesh.h"

namespace obscura {

// Parallelogram corner, corner+edge_u, corner+edge_u+edge_v, corner+edge_v (two triangles).
// Its normal is normalize(cross(edge_u, edge_v)); uv (0,0) at the corner, u along edge_u.
TriangleMesh make_quad(Vec3 corner, Vec3 edge_u, Vec3 edge_v);

// Axis-aligned box with outward normals; 24 vertices (4 per face) so that shading is flat, with
// uvs 0..1 on every face.
TriangleMesh make_box(Vec3 lo, Vec3 hi);

// UV sphere with smooth normals and uvs (u around the +y axis, v from the south pole to the north).
// segments_longitude >= 3, segments_latitude >= 2 (smaller values are raised to those). The mesh is
// closed: seam and pole vertices are duplicated only for their uvs and have bit-identical
// positions. `inward` flips winding and normals, so that the front faces the centre (enclosures).
TriangleMesh make_sphere(Vec3 center, float radius, int segments_longitude, int segments_latitude, bool inward = false);

// Surface of revolution about the +y axis through `center`: `profile` lists (radius, height)
// points from bottom to top; `segments` (>= 3) around the axis. A profile that starts and ends on
// the axis (radius 0) gives a closed mesh, facing outwards where the profile runs with the solid
// on its left (up the outside, down an inner wall). Smooth normals from the profile's tangents;
// uvs: u around the axis, v along the profile.
TriangleMesh make_lathe(Vec3 center, const std::vector<Vec2>& profile, int segments);

}  // namespace obscura
