// A uniform grid over bake element positions, built once, answering which elements may reach a
// box: those within a distance of it (each element may add its own radius: a patch's ray origins
// spread over it) and, optionally, whose hemisphere (the side its geometric normal faces) sees
// some of it. For MovingObjectBake's query of the elements around a moved object.
#pragma once

#include <cstdint>
#include <vector>

#include "bake/bake_elements.h"
#include "core/bounds.h"

namespace obscura {

// Whether element point `p` with geometric normal `ng` and origin spread `radius` can send a ray
// of length `reach` into `box`: the box within reach + radius of p and, with `hemisphere`, a
// corner of it on the normal's side of p's plane (within `margin`).
bool element_reaches(Vec3 p, Vec3 ng, float radius, const Bounds3& box, float reach, bool hemisphere, float margin);

// The radius of the spread of an element's ray origins about `position`: a patch's farthest
// corner, a vertex's nudged origin.
float element_radius(const TriangleMesh& mesh, const BakeElement& e, BakeTarget target);

class ElementGrid {
 public:
  ElementGrid() = default;
  // Grids `members` (indices into `elements`), each with its radius.
  ElementGrid(const std::vector<BakeElement>& elements, std::vector<uint32_t> members, std::vector<float> radius);

  // Appends to `out` the members for which element_reaches() holds (unordered).
  void query(const std::vector<BakeElement>& elements, const Bounds3& box, float reach, bool hemisphere, float margin,
             std::vector<uint32_t>& out) const;
  size_t size() const { return members_.size(); }

 private:
  Bounds3 bounds_;
  float cell_ = 1;
  int dims_[3] = {1, 1, 1};
  float max_radius_ = 0;
  std::vector<uint32_t> cell_start_;   // CSR: members of cell c are order_[cell_start_[c] .. cell_start_[c + 1])
  std::vector<uint32_t> order_;        // element indices sorted by cell
  std::vector<float> order_radius_;    // their radii, same order
  std::vector<uint32_t> members_;
};

}  // namespace obscura
