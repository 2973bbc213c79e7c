#include "accel/ray_scene.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "core/error.h"

namespace obscura {

namespace {

float offset_scale(Vec3 p) {
  // ~64 float ulps of the largest coordinate, and never below an absolute floor for points near 0.
  const float m = std::max(std::fabs(p.x), std::max(std::fabs(p.y), std::fabs(p.z)));
  return 1e-5f + m * 8e-6f;
}

uint64_t mix_bits(uint64_t h, uint64_t v) {
  h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  h ^= h >> 31;
  h *= 0xd6e8feb86659fd93ull;
  return h ^ (h >> 32);
}

uint32_t float_bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

// A number in [0, 1) fixed by the ray (origin and direction, bit for bit) and the triangle it
// meets: every query of the same ray decides alike, on any thread, and different rays are
// independent. The ray is all a filter function sees, so it stands in for a sampler key.
float coverage_draw(const RTCFilterFunctionNArguments* args, unsigned i, uint32_t object, uint32_t tri) {
  const unsigned n = args->N;
  uint64_t h = mix_bits(object, tri);
  for (float f : {RTCRayN_org_x(args->ray, n, i), RTCRayN_org_y(args->ray, n, i), RTCRayN_org_z(args->ray, n, i),
                  RTCRayN_dir_x(args->ray, n, i), RTCRayN_dir_y(args->ray, n, i), RTCRayN_dir_z(args->ray, n, i)})
    h = mix_bits(h, float_bits(f));
  return float(h >> 40) * 0x1p-24f;
}

// Embree filter (intersect and occluded): rejects hits where the alpha coverage is below the
// cutoff (mask), or with probability 1 - coverage (blend).
void alpha_filter(const RTCFilterFunctionNArguments* args) {
  const auto* cut = static_cast<const detail::AlphaCut*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const uint32_t tri = RTCHitN_primID(args->hit, args->N, i);
    float coverage = cut->factor;
    if (cut->alpha) {
      const float b1 = RTCHitN_u(args->hit, args->N, i), b2 = RTCHitN_v(args->hit, args->N, i);
      Vec2 uv(0, 0);
      const TriangleMesh& mesh = *cut->mesh;
      if (!mesh.uvs.empty()) {
        const uint32_t i0 = mesh.indices[3 * tri], i1 = mesh.indices[3 * tri + 1], i2 = mesh.indices[3 * tri + 2];
        uv = mesh.uvs[i0] * (1.0f - b1 - b2) + mesh.uvs[i1] * b1 + mesh.uvs[i2] * b2;
      }
      coverage *= cut->alpha->alpha(uv);
    }
    const bool hole = cut->blend ? coverage_draw(args, i, cut->object, tri) >= coverage : coverage < cut->cutoff;
    if (hole) args->valid[i] = 0;
  }
}

}  // namespace

Ray spawn_ray(Vec3 p, Vec3 ng, Vec3 dir, float tmax) {
  const float side = dot(ng, dir) >= 0 ? 1.0f : -1.0f;
  const float eps = offset_scale(p);
  return Ray{p + ng * (side * eps), dir, tmax};
}

Vec3 offset_origin(Vec3 p, Vec3 ng) { return p + ng * offset_scale(p); }

Ray spawn_ray_to(Vec3 p, Vec3 ng, Vec3 target) {
  const Vec3 d = target - p;
  const float dist = length(d);
  const Vec3 dir = d / dist;
  Ray r = spawn_ray(p, ng, dir);
  // Stop short of the target by the same relative margin the origin was pushed by.
  r.tmax = std::max(0.0f, dist * (1.0f - 1e-4f) - offset_scale(target));
  return r;
}

namespace {

RTCScene new_scene(const EmbreeDevice& device) {
  RTCScene scene = rtcNewScene(device.handle());
  rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_MEDIUM);
  return scene;
}

// Row-major 3x4, Embree's RTC_FORMAT_FLOAT3X4_ROW_MAJOR.
void set_instance_transform(RTCGeometry instance, const Transform& t) {
  float m[12];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) m[4 * r + c] = t.at(r, c);
  rtcSetGeometryTransform(instance, 0, RTC_FORMAT_FLOAT3X4_ROW_MAJOR, m);
}

bool finite(const Transform& t) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c)
      if (!std::isfinite(t.at(r, c))) return false;
  return true;
}

}  // namespace

RayScene::RayScene(const EmbreeDevice& device, const Scene& scene, const RaySceneOptions& options)
    : scene_(scene), device_(&device) {
  const auto start = std::chrono::steady_clock::now();
  const uint32_t object_count = static_cast<uint32_t>(scene.objects.size());
  dynamic_slot_.assign(object_count, -1);
  for (uint32_t object : options.dynamic_objects) {
    if (object >= object_count)
      throw InputError(scene.source, "dynamic_objects",
                       "object " + std::to_string(object) + " out of range (the scene has " + std::to_string(object_count) + ")");
    if (dynamic_slot_[object] >= 0)
      throw InputError(scene.source, "dynamic_objects", "object '" + scene.objects[object].name + "' named twice");
    dynamic_slot_[object] = static_cast<int32_t>(dynamic_.size());
    dynamic_.push_back({object});
  }
  handle_ = new_scene(device);
  const bool per_object = options.static_layout == StaticLayout::kPerObject;
  if (!dynamic_.empty() && !per_object) static_scene_ = new_scene(device);
  alpha_cuts_.reserve(scene.objects.size());  // filter functions point into it: no reallocation
  for (uint32_t id = 0; id < object_count; ++id) {
    const TriangleMesh& mesh = scene.objects[id].mesh;
    RTCGeometry geometry = rtcNewGeometry(device.handle(), RTC_GEOMETRY_TYPE_TRIANGLE);
    // Embree may read 16 bytes from the last vertex: one spare float3 of padding.
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                 3 * sizeof(float), mesh.positions.size() + 1));
    auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                   3 * sizeof(uint32_t), mesh.triangle_count()));
    if (!vertices || !indices) {
      rtcReleaseGeometry(geometry);
      device.check("allocating geometry for '" + scene.objects[id].name + "'");
      throw SystemError("Embree could not allocate geometry for '" + scene.objects[id].name + "'");
    }
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
      vertices[3 * i] = mesh.positions[i].x;
      vertices[3 * i + 1] = mesh.positions[i].y;
      vertices[3 * i + 2] = mesh.positions[i].z;
    }
    std::copy(mesh.indices.begin(), mesh.indices.end(), indices);
    const Material& material = scene.materials[scene.objects[id].material];
    if (material.is_alpha_cut()) {
      alpha_cuts_.push_back({&mesh, material.alpha_texture.get(), material.alpha_factor, material.alpha_cutoff,
                             material.alpha_mode == Material::AlphaMode::kBlend, id});
      rtcSetGeometryUserData(geometry, &alpha_cuts_.back());
      rtcSetGeometryIntersectFilterFunction(geometry, alpha_filter);
      rtcSetGeometryOccludedFilterFunction(geometry, alpha_filter);
    }
    rtcCommitGeometry(geometry);
    // Every geometry keeps the object's index as its id, in whichever scene holds it, so a hit's
    // geomID is the object for flat and instanced scenes alike (the instance id is not needed).
    if (dynamic_.empty()) {
      rtcAttachGeometryByID(handle_, geometry, id);
      bounds_.extend(mesh.bounds());
    } else if (is_dynamic(id)) {
      Dynamic& d = dynamic_[dynamic_slot_[id]];
      d.scene = new_scene(device);
      rtcAttachGeometryByID(d.scene, geometry, id);
      rtcCommitScene(d.scene);
      d.instance = rtcNewGeometry(device.handle(), RTC_GEOMETRY_TYPE_INSTANCE);
      rtcSetGeometryInstancedScene(d.instance, d.scene);
      d.dirty = true;  // placed at the identity until set_transform
      rtcAttachGeometryByID(handle_, d.instance, id);
    } else if (per_object) {
      RTCScene own = new_scene(device);
      static_scenes_.push_back(own);
      rtcAttachGeometryByID(own, geometry, id);
      rtcCommitScene(own);
      RTCGeometry instance = rtcNewGeometry(device.handle(), RTC_GEOMETRY_TYPE_INSTANCE);
      rtcSetGeometryInstancedScene(instance, own);
      set_instance_transform(instance, Transform());
      rtcCommitGeometry(instance);
      rtcAttachGeometryByID(handle_, instance, id);
      rtcReleaseGeometry(instance);
      static_bounds_.extend(mesh.bounds());
    } else {
      rtcAttachGeometryByID(static_scene_, geometry, id);
      static_bounds_.extend(mesh.bounds());
    }
    rtcReleaseGeometry(geometry);
  }
  if (static_scene_) {
    rtcCommitScene(static_scene_);
    RTCGeometry instance = rtcNewGeometry(device.handle(), RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(instance, static_scene_);
    set_instance_transform(instance, Transform());
    rtcCommitGeometry(instance);
    rtcAttachGeometryByID(handle_, instance, object_count);  // an id no object has
    rtcReleaseGeometry(instance);
  }
  if (!dynamic_.empty()) commit();
  else rtcCommitScene(handle_);
  device.check("building the ray-tracing scene");
  // Packet streams can move a hit's t by an ULP with the rays grouped alongside: with objects
  // that move, every ray answers alone, so recomputing any subset gives the same bits.
  packet_streams_ = dynamic_.empty() && scene.triangle_count() <= kPacketStreamTriangles;
  native_packets16_ = rtcGetDeviceProperty(device.handle(), RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED) != 0;
  build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

RayScene::RayScene(const RayScene& geometry, const Scene& lit)
    : scene_(lit),
      handle_(geometry.handle_),
      bounds_(geometry.bounds_),
      packet_streams_(geometry.packet_streams_),
      native_packets16_(geometry.native_packets16_),
      device_(geometry.device_) {
  if (geometry.has_dynamic_objects()) throw std::invalid_argument("a relit ray scene needs a scene without dynamic objects");
  const Scene& g = geometry.scene_;
  bool same = g.objects.size() == lit.objects.size();
  for (size_t o = 0; same && o < g.objects.size(); ++o) {
    const TriangleMesh &a = g.objects[o].mesh, &b = lit.objects[o].mesh;
    same = g.objects[o].material == lit.objects[o].material && a.indices == b.indices &&
           a.positions.size() == b.positions.size() &&
           std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * sizeof(Vec3)) == 0;
  }
  if (!same) throw std::invalid_argument("a relit ray scene needs the geometry it views, unchanged");
  // The alpha-cut filters keep pointing into `geometry`'s tables, which is why it must outlive us.
  rtcRetainScene(handle_);
}

void RayScene::set_transform(uint32_t object, const Transform& rest_to_world) {
  if (!is_dynamic(object)) {
    const std::string name = object < scene_.objects.size() ? "'" + scene_.objects[object].name + "'" : std::to_string(object);
    throw InputError(scene_.source, "set_transform", "object " + name + " was not made dynamic when the ray scene was built");
  }
  if (!finite(rest_to_world))
    throw InputError(scene_.source, "set_transform", "transform of '" + scene_.objects[object].name + "' is not finite");
  Dynamic& d = dynamic_[dynamic_slot_[object]];
  d.pending = rest_to_world;
  d.dirty = true;
}

void RayScene::commit() {
  if (dynamic_.empty()) return;
  for (Dynamic& d : dynamic_) {
    if (!d.dirty) continue;
    d.transform = d.pending;
    d.dirty = false;
    set_instance_transform(d.instance, d.transform);
    rtcCommitGeometry(d.instance);
    // Exact world bounds (the moved vertices, not the moved rest box), as a flat scene of the
    // moved mesh would have: linear in the object's vertices, paid only for objects that moved.
    d.bounds = Bounds3();
    for (const Vec3& p : scene_.objects[d.object].mesh.positions) d.bounds.extend(d.transform.point(p));
  }
  rtcCommitScene(handle_);
  device_->check("updating the moving objects");
  bounds_ = static_bounds_;
  for (const Dynamic& d : dynamic_) bounds_.extend(d.bounds);
}

Bounds3 RayScene::object_bounds(uint32_t object) const {
  if (is_dynamic(object)) return dynamic_[dynamic_slot_[object]].bounds;
  return scene_.objects.at(object).mesh.bounds();
}

RayScene::~RayScene() {
  rtcReleaseScene(handle_);
  for (Dynamic& d : dynamic_) {
    if (d.instance) rtcReleaseGeometry(d.instance);
    if (d.scene) rtcReleaseScene(d.scene);
  }
  if (static_scene_) rtcReleaseScene(static_scene_);
  for (RTCScene s : static_scenes_) rtcReleaseScene(s);
}


void RayScene::intersect(RayStream& stream, bool coherent) const {
  if (stream.rays_.empty()) return;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  if (!packet_streams_ && !coherent) {
    for (RTCRayHit& rh : stream.rays_) rtcIntersect1(handle_, &context, &rh);
    return;
  }
  // Rays leaving nearby points in a hemisphere: coherent enough for Embree's stream sorting.
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcIntersect1M(handle_, &context, stream.rays_.data(), static_cast<unsigned>(stream.rays_.size()), sizeof(RTCRayHit));
}

void RayScene::occluded(RayStream& stream) const {
  if (stream.rays_.empty()) return;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  if (!packet_streams_) {
    for (RTCRayHit& rh : stream.rays_) rtcOccluded1(handle_, &context, &rh.ray);
    return;
  }
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcOccluded1M(handle_, &context, &stream.rays_.data()->ray, static_cast<unsigned>(stream.rays_.size()),
                sizeof(RTCRayHit));
}

void RayScene::occluded(OcclusionStream& stream) const {
  stream.close_packets();
  const uint32_t packets = stream.packet_count_;
  if (packets == 0) return;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  if (!native_packets16_) {  // Embree splits the packets into what the CPU has
    for (uint32_t p = 0; p < packets; ++p)  // lanes past the fill: inactive (tnear 0 > tfar)
      for (uint32_t i = stream.fill_[p]; i < OcclusionStream::kWidth; ++i) stream.packets_[p].tfar[i] = -1.0f;
    rtcOccludedNM(handle_, &context, reinterpret_cast<RTCRayN*>(stream.packets_.data()), OcclusionStream::kWidth,
                  packets, sizeof(RTCRay16));
    return;
  }
  alignas(64) int valid[OcclusionStream::kWidth];
  for (uint32_t p = 0; p < packets; ++p) {
    for (uint32_t i = 0; i < OcclusionStream::kWidth; ++i) valid[i] = i < stream.fill_[p] ? -1 : 0;
    rtcOccluded16(valid, handle_, &context, &stream.packets_[p]);
  }
}

SurfacePoint RayScene::surface(const Ray& ray, const Hit& hit) const {
  const SceneObject& object = scene_.objects[hit.object];
  const TriangleMesh& mesh = object.mesh;
  const uint32_t i0 = mesh.indices[3 * hit.triangle], i1 = mesh.indices[3 * hit.triangle + 1],
                 i2 = mesh.indices[3 * hit.triangle + 2];
  const float b0 = 1.0f - hit.b1 - hit.b2;
  const Vec3 p0 = mesh.positions[i0], p1 = mesh.positions[i1], p2 = mesh.positions[i2];
  // A dynamic object's hit is found in its rest space (the same triangle and barycentrics):
  // its surface is the rest one moved by the transform.
  const Transform* placed = transform(hit.object);
  SurfacePoint s;
  s.object = hit.object;
  s.triangle = hit.triangle;
  s.material = object.material;
  // Barycentric interpolation is more accurate than origin + t * direction far from the origin.
  s.position = p0 * b0 + p1 * hit.b1 + p2 * hit.b2;
  Vec3 ng = normalize(cross(p1 - p0, p2 - p0));
  if (placed) {
    s.position = placed->point(s.position);
    // As TriangleMesh::apply places a mesh: normals by the inverse transpose, and a mirroring
    // transform swaps the winding, so the front stays on the normal's side.
    ng = placed->normal(ng);
  }
  s.front_face = dot(ng, ray.direction) < 0;
  Vec3 ns = ng;
  if (!mesh.normals.empty()) {
    Vec3 n = mesh.normals[i0] * b0 + mesh.normals[i1] * hit.b1 + mesh.normals[i2] * hit.b2;
    if (placed) n = placed->normal(n);
    const float len = length(n);
    if (len > 0) ns = n / len;
    // Shading normals that disagree with the winding are treated as flipped winding.
    if (dot(ns, ng) < 0) ns = -ns;
  }
  if (!s.front_face) {
    ng = -ng;
    ns = -ns;
  }
  s.geometric_normal = ng;
  s.shading_normal = ns;
  if (!mesh.uvs.empty()) s.uv = mesh.uvs[i0] * b0 + mesh.uvs[i1] * hit.b1 + mesh.uvs[i2] * hit.b2;
  return s;
}

}  // namespace obscura
