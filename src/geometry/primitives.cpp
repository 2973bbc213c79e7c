#include "geometry/primitives.h"

#include <algorithm>
#include <cmath>

namespace obscura {

TriangleMesh make_quad(Vec3 corner, Vec3 edge_u, Vec3 edge_v) {
  TriangleMesh m;
  const Vec3 c = cross(edge_u, edge_v);
  const float len = length(c);
  const Vec3 n = len > 0 ? c / len : Vec3(0, 0, 1);
  m.positions = {corner, corner + edge_u, corner + edge_u + edge_v, corner + edge_v};
  m.normals = {n, n, n, n};
  m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

TriangleMesh make_box(Vec3 lo, Vec3 hi) {
  const Vec3 d = hi - lo;
  const Vec3 ex(d.x, 0, 0), ey(0, d.y, 0), ez(0, 0, d.z);
  // Each face as (corner, edge_u, edge_v) with cross(edge_u, edge_v) pointing out of the box.
  struct Face { Vec3 corner, u, v; };
  const Face faces[6] = {
      {lo, ez, ey},             // -x
      {lo + ex, ey, ez},        // +x
      {lo, ex, ez},             // -y
      {lo + ey, ez, ex},        // +y
      {lo, ey, ex},             // -z
      {lo + ez, ex, ey},        // +z
  };
  TriangleMesh box;
  for (const Face& f : faces) box.append(make_quad(f.corner, f.u, f.v));
  return box;
}

TriangleMesh make_sphere(Vec3 center, float radius, int segments_longitude, int segments_latitude, bool inward) {
  const int nu = std::max(segments_longitude, 3), nv = std::max(segments_latitude, 2);
  constexpr double kPi = 3.14159265358979323846;
  TriangleMesh m;
  // Unit directions per ring and meridian, computed once so that the seam (j = nu) and the poles
  // repeat exactly the same positions.
  std::vector<double> cos_phi(nu + 1), sin_phi(nu + 1);
  for (int j = 0; j <= nu; ++j) {
    const double phi = 2 * kPi * (j % nu) / nu;
    cos_phi[j] = std::cos(phi);
    sin_phi[j] = std::sin(phi);
  }
  for (int i = 0; i <= nv; ++i) {
    // theta from the south pole (i = 0) to the north pole (i = nv).
    const double theta = kPi * i / nv;
    const double y = i == 0 ? -1.0 : (i == nv ? 1.0 : -std::cos(theta));
    const double r = (i == 0 || i == nv) ? 0.0 : std::sin(theta);
    for (int j = 0; j <= nu; ++j) {
      const Vec3 dir(static_cast<float>(r * cos_phi[j]), static_cast<float>(y), static_cast<float>(-r * sin_phi[j]));
      m.positions.push_back(center + dir * radius);
      m.normals.push_back(inward ? -dir : dir);
      m.uvs.push_back({static_cast<float>(j) / nu, static_cast<float>(i) / nv});
    }
  }
  const auto vertex = [nu](int i, int j) { return static_cast<uint32_t>(i * (nu + 1) + j); };
  const auto triangle = [&](uint32_t a, uint32_t b, uint32_t c) {
    if (inward) std::swap(b, c);
    m.indices.insert(m.indices.end(), {a, b, c});
  };
  // Going up in i and round in j (phi increasing clockwise seen from +y because z = -r sin(phi)),
  // (i,j) -> (i,j+1) -> (i+1,j+1) winds counter-clockwise seen from outside.
  for (int i = 0; i < nv; ++i) {
    for (int j = 0; j < nu; ++j) {
      const uint32_t a = vertex(i, j), b = vertex(i, j + 1), c = vertex(i + 1, j + 1), d = vertex(i + 1, j);
      if (i == 0) triangle(a, c, d);            // south cap: a and b are the pole
      else if (i == nv - 1) triangle(a, b, c);  // north cap: c and d are the pole
      else {
        triangle(a, b, c);
        triangle(a, c, d);
      }
    }
  }
  return m;
}

TriangleMesh make_lathe(Vec3 center, const std::vector<Vec2>& profile, int segments) {
  const int nu = std::max(segments, 3);
  const int nv = static_cast<int>(profile.size());
  TriangleMesh m;
  if (nv < 2) return m;
  constexpr double kPi = 3.14159265358979323846;
  std::vector<double> cos_phi(nu + 1), sin_phi(nu + 1);
  for (int j = 0; j <= nu; ++j) {
    const double phi = 2 * kPi * (j % nu) / nu;
    cos_phi[j] = std::cos(phi);
    sin_phi[j] = std::sin(phi);
  }
  for (int i = 0; i < nv; ++i) {
    // Tangent of the profile by central differences; the outward normal is the tangent turned clockwise.
    const Vec2 a = profile[std::max(i - 1, 0)], b = profile[std::min(i + 1, nv - 1)];
    const Vec2 t = b - a;
    float nr = t.y, ny = -t.x;
    const float len = std::sqrt(nr * nr + ny * ny);
    if (len > 0) nr /= len, ny /= len;
    const float r = profile[i].x;
    if (r == 0) nr = 0, ny = ny >= 0 ? 1.0f : -1.0f;  // on the axis: straight up or down
    for (int j = 0; j <= nu; ++j) {
      const float c = static_cast<float>(cos_phi[j]), s = static_cast<float>(-sin_phi[j]);
      m.positions.push_back(center + Vec3(r * c, profile[i].y, r * s));
      m.normals.push_back(normalize(Vec3(nr * c, ny, nr * s)));
      m.uvs.push_back({static_cast<float>(j) / nu, static_cast<float>(i) / (nv - 1)});
    }
  }
  const auto vertex = [nu](int i, int j) { return static_cast<uint32_t>(i * (nu + 1) + j); };
  for (int i = 0; i + 1 < nv; ++i) {
    for (int j = 0; j < nu; ++j) {
      const uint32_t a = vertex(i, j), b = vertex(i, j + 1), c = vertex(i + 1, j + 1), d = vertex(i + 1, j);
      // Skip the zero-area half of a quad that touches the axis.
      if (profile[i].x != 0) m.indices.insert(m.indices.end(), {a, b, c});
      if (profile[i + 1].x != 0) m.indices.insert(m.indices.end(), {a, c, d});
    }
  }
  return m;
}

}  // namespace obscura
