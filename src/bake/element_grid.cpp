#include "bake/element_grid.h"

#include <algorithm>
#include <cmath>

namespace obscura {

bool element_reaches(Vec3 p, Vec3 ng, float radius, const Bounds3& box, float reach, bool hemisphere, float margin) {
  if (box.empty()) return false;
  const Vec3 below = box.lo - p, above = p - box.hi;
  const Vec3 gap(std::max({below.x, above.x, 0.0f}), std::max({below.y, above.y, 0.0f}),
                 std::max({below.z, above.z, 0.0f}));
  const float limit = reach + radius + margin;
  if (dot(gap, gap) > limit * limit) return false;
  if (!hemisphere) return true;
  // Rays leave on the normal's side of the element's plane (a patch's origins all lie in it):
  // the box must have a corner there.
  for (int k = 0; k < 8; ++k) {
    const Vec3 c((k & 1) ? box.hi.x : box.lo.x, (k & 2) ? box.hi.y : box.lo.y, (k & 4) ? box.hi.z : box.lo.z);
    if (dot(c - p, ng) > -margin) return true;
  }
  return false;
}

float element_radius(const TriangleMesh& mesh, const BakeElement& e, BakeTarget target) {
  if (target != BakeTarget::Patch) return length(e.origin - e.position);
  float r = 0;
  const uint32_t* tri = &mesh.indices[3 * size_t(e.triangle)];
  for (const Vec2& b : e.corner) {
    const Vec3 q = mesh.positions[tri[0]] * (1 - b.x - b.y) + mesh.positions[tri[1]] * b.x + mesh.positions[tri[2]] * b.y;
    r = std::max(r, length(q - e.origin));
  }
  return r;
}

ElementGrid::ElementGrid(const std::vector<BakeElement>& elements, std::vector<uint32_t> members,
                         std::vector<float> radius)
    : members_(std::move(members)) {
  for (uint32_t i : members_) bounds_.extend(elements[i].origin);
  for (float r : radius) max_radius_ = std::max(max_radius_, r);
  if (members_.empty()) {
    cell_start_.assign(2, 0);
    return;
  }
  // About one element per cell along a surface's worth of cells: cbrt(n) cells on the longest side.
  const Vec3 d = bounds_.diagonal();
  const float longest = std::max({d.x, d.y, d.z});
  const float per_side = std::max(1.0f, std::floor(std::cbrt(float(members_.size()))));
  cell_ = longest > 0 ? longest / per_side : 1.0f;
  for (int a = 0; a < 3; ++a) dims_[a] = std::max(1, std::min(int(per_side), int(std::ceil(d[a] / cell_)) + 1));
  const auto cell_of = [&](Vec3 p) {
    size_t c = 0;
    for (int a = 2; a >= 0; --a) {
      const int k = std::clamp(int((p[a] - bounds_.lo[a]) / cell_), 0, dims_[a] - 1);
      c = c * dims_[a] + k;
    }
    return c;
  };
  const size_t cells = size_t(dims_[0]) * dims_[1] * dims_[2];
  cell_start_.assign(cells + 1, 0);
  std::vector<size_t> cell(members_.size());
  for (size_t k = 0; k < members_.size(); ++k) ++cell_start_[(cell[k] = cell_of(elements[members_[k]].origin)) + 1];
  for (size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  order_.resize(members_.size());
  order_radius_.resize(members_.size());
  std::vector<uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (size_t k = 0; k < members_.size(); ++k) {
    const uint32_t slot = fill[cell[k]]++;
    order_[slot] = members_[k];
    order_radius_[slot] = radius[k];
  }
}

void ElementGrid::query(const std::vector<BakeElement>& elements, const Bounds3& box, float reach, bool hemisphere,
                        float margin, std::vector<uint32_t>& out) const {
  if (members_.empty() || box.empty()) return;
  const float grow = reach + max_radius_ + margin;
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    const float l = (box.lo[a] - grow - bounds_.lo[a]) / cell_, h = (box.hi[a] + grow - bounds_.lo[a]) / cell_;
    if (h < 0 || l >= float(dims_[a]) + 1) return;  // the grown box misses every cell
    lo[a] = std::clamp(int(std::floor(l)), 0, dims_[a] - 1);
    hi[a] = std::clamp(int(std::floor(h)), 0, dims_[a] - 1);
  }
  for (int z = lo[2]; z <= hi[2]; ++z)
    for (int y = lo[1]; y <= hi[1]; ++y)
      for (int x = lo[0]; x <= hi[0]; ++x) {
        const size_t c = (size_t(z) * dims_[1] + y) * dims_[0] + x;
        for (uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
          const BakeElement& e = elements[order_[k]];
          if (element_reaches(e.origin, e.geometric_normal, order_radius_[k], box, reach, hemisphere, margin))
            out.push_back(order_[k]);
        }
      }
}

}  // namespace obscura
