// Affine transform (3x4 matrix): object-to-world placement of meshes and primitives.
#pragma once

#include <array>
#include <cmath>

#include "core/vec.h"

namespace obscura {

class Transform {
 public:
  Transform() = default;  // identity
  static Transform translate(Vec3 t) {
    Transform m;
    m.a_[0][3] = t.x; m.a_[1][3] = t.y; m.a_[2][3] = t.z;
    return m;
  }
  static Transform scale(Vec3 s) {
    Transform m;
    m.a_[0][0] = s.x; m.a_[1][1] = s.y; m.a_[2][2] = s.z;
    return m;
  }
  // Rotation by `degrees` about `axis` (right-handed).
  static Transform rotate(float degrees, Vec3 axis) {
    const Vec3 u = normalize(axis);
    const float r = degrees * 3.14159265358979f / 180.0f, c = std::cos(r), s = std::sin(r), k = 1 - c;
    Transform m;
    m.a_[0] = {c + u.x * u.x * k, u.x * u.y * k - u.z * s, u.x * u.z * k + u.y * s, 0};
    m.a_[1] = {u.y * u.x * k + u.z * s, c + u.y * u.y * k, u.y * u.z * k - u.x * s, 0};
    m.a_[2] = {u.z * u.x * k - u.y * s, u.z * u.y * k + u.x * s, c + u.z * u.z * k, 0};
    return m;
  }
  // Row-major 3x4 or 4x4 (last row ignored) matrix.
  static Transform from_rows(const std::array<std::array<float, 4>, 3>& rows) {
    Transform m;
    m.a_ = rows;
    return m;
  }
  // this * o: apply o first.
  Transform operator*(const Transform& o) const {
    Transform m;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 4; ++j)
        m.a_[i][j] = a_[i][0] * o.a_[0][j] + a_[i][1] * o.a_[1][j] + a_[i][2] * o.a_[2][j] + (j == 3 ? a_[i][3] : 0);
    return m;
  }
  Vec3 point(Vec3 p) const { return linear(p) + Vec3(a_[0][3], a_[1][3], a_[2][3]); }
  Vec3 vector(Vec3 v) const { return linear(v); }
  // Normals transform by the inverse transpose; the cofactor matrix gives that up to a positive
  // scale for orientation-preserving transforms and a flip otherwise, which the sign fixes.
  Vec3 normal(Vec3 n) const {
    const Vec3 c0(a_[0][0], a_[1][0], a_[2][0]), c1(a_[0][1], a_[1][1], a_[2][1]), c2(a_[0][2], a_[1][2], a_[2][2]);
    const Vec3 r0 = cross(c1, c2), r1 = cross(c2, c0), r2 = cross(c0, c1);
    const float det = dot(c0, r0);
    Vec3 out = r0 * n.x + r1 * n.y + r2 * n.z;
    if (det < 0) out = -out;
    const float len = length(out);
    return len > 0 ? out / len : n;
  }
  bool flips_orientation() const {
    const Vec3 c0(a_[0][0], a_[1][0], a_[2][0]), c1(a_[0][1], a_[1][1], a_[2][1]), c2(a_[0][2], a_[1][2], a_[2][2]);
    return dot(c0, cross(c1, c2)) < 0;
  }
  float at(int row, int col) const { return a_[row][col]; }
  // The inverse (in double precision, then rounded), for a non-singular transform.
  Transform inverse() const {
    double m[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) m[i][j] = a_[i][j];
    const double c00 = m[1][1] * m[2][2] - m[1][2] * m[2][1], c01 = m[1][2] * m[2][0] - m[1][0] * m[2][2],
                 c02 = m[1][0] * m[2][1] - m[1][1] * m[2][0];
    const double det = m[0][0] * c00 + m[0][1] * c01 + m[0][2] * c02;
    const double inv[3][3] = {{c00 / det, (m[0][2] * m[2][1] - m[0][1] * m[2][2]) / det, (m[0][1] * m[1][2] - m[0][2] * m[1][1]) / det},
                              {c01 / det, (m[0][0] * m[2][2] - m[0][2] * m[2][0]) / det, (m[0][2] * m[1][0] - m[0][0] * m[1][2]) / det},
                              {c02 / det, (m[0][1] * m[2][0] - m[0][0] * m[2][1]) / det, (m[0][0] * m[1][1] - m[0][1] * m[1][0]) / det}};
    Transform out;
    for (int i = 0; i < 3; ++i) {
      double t = 0;
      for (int j = 0; j < 3; ++j) {
        out.a_[i][j] = static_cast<float>(inv[i][j]);
        t -= inv[i][j] * a_[j][3];
      }
      out.a_[i][3] = static_cast<float>(t);
    }
    return out;
  }

 private:
  Vec3 linear(Vec3 v) const {
    return {a_[0][0] * v.x + a_[0][1] * v.y + a_[0][2] * v.z, a_[1][0] * v.x + a_[1][1] * v.y + a_[1][2] * v.z,
            a_[2][0] * v.x + a_[2][1] * v.y + a_[2][2] * v.z};
  }
  std::array<std::array<float, 4>, 3> a_{{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}}};
};

}  // namespace obscura
