// Moving objects (issue 12): the ray rate of the instanced ray scene against the flat one on the
// same rays, the per-frame update cost (set_transform + commit), and the incremental obscurance
// updates of MovingObjectBake against a from-scratch bake of the same frame. It validates as it
// times: instanced and flat hits must agree (object and triangle; a few rays grazing an edge may
// not) and the last frame's incremental values must equal the from-scratch bake bit for bit, or
// it exits with status 1.
//
//   obscura_moving_object [--sizes 10000,100000,1000000] [--rays 64] [--frames 40] [--threads T] [--layouts]
//
// --layouts: only the ray rate with different sets of objects as instances (which layout of the
// static objects traces fastest).
//
// Scene per size N: a room of subdivided grids (floor 1 x 1, three walls 0.5 high; about N
// vertices, the bake's elements) and a 0.07 box moving along a circle on the floor, 0.01 per frame;
// dmax 0.1 (the box and its reach touch about 3 % of the elements).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "bake/moving_object_bake.h"
#include "core/frame.h"
#include "geometry/primitives.h"
#include "sampling/hash.h"
#include "sampling/warp.h"

using namespace obscura;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// nu x nv vertices over corner + [0,1] eu + [0,1] ev, facing cross(eu, ev).
TriangleMesh grid(Vec3 corner, Vec3 eu, Vec3 ev, int nu, int nv) {
  TriangleMesh m;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) m.positions.push_back(corner + eu * (float(i) / (nu - 1)) + ev * (float(j) / (nv - 1)));
  for (int j = 0; j + 1 < nv; ++j)
    for (int i = 0; i + 1 < nu; ++i) {
      const uint32_t a = j * nu + i, b = a + 1, c = a + nu, d = c + 1;
      m.indices.insert(m.indices.end(), {a, b, c, b, d, c});
    }
  return m;
}

Scene room(size_t elements) {
  Scene s;
  s.source = "bench:room";
  Material white;
  white.name = "white";
  white.color = Rgb(0.7f);
  Material red = white;
  red.name = "red";
  red.color = Rgb(0.7f, 0.1f, 0.1f);
  const uint32_t w = s.add_material(white), r = s.add_material(red);
  const int n = std::max(4, int(std::sqrt(double(elements) / 2.5))), h = std::max(2, n / 2);
  s.objects.push_back({"floor", grid({0, 0, 0}, {0, 0, 1}, {1, 0, 0}, n, n), w});
  s.objects.push_back({"back", grid({0, 0, 0}, {1, 0, 0}, {0, 0.5f, 0}, n, h), w});
  s.objects.push_back({"left", grid({0, 0, 0}, {0, 0.5f, 0}, {0, 0, 1}, h, n), r});
  s.objects.push_back({"right", grid({1, 0, 0}, {0, 0, 1}, {0, 0.5f, 0}, n, h), w});
  s.objects.push_back({"box", make_box({-0.035f, 0, -0.035f}, {0.035f, 0.07f, 0.035f}), r});
  return s;
}

Transform pose(int frame) {
  const float a = 0.01f * frame / 0.3f;  // 0.01 along a circle of radius 0.3 per frame
  return Transform::translate({0.5f + 0.3f * std::cos(a), 0, 0.5f + 0.3f * std::sin(a)}) * Transform::rotate(a * 57.3f, {0, 1, 0});
}

// Obscurance rays from random points of the floor and walls (cosine about the normal, dmax long).
std::vector<Ray> rays_of(const RayScene& flat, size_t count, float dmax) {
  std::vector<Ray> out;
  const Vec3 centre(0.5f, 0.25f, 0.5f);
  for (uint64_t i = 0; out.size() < count; ++i) {
    const Ray probe{centre, uniform_sphere({hash_to_float(hash_combine(i, 1)), hash_to_float(hash_combine(i, 2))})};
    Hit hit;
    if (!flat.intersect(probe, &hit)) continue;
    const SurfacePoint sp = flat.surface(probe, hit);
    for (uint64_t k = 0; k < 16; ++k) {
      const Vec3 d = Frame(sp.shading_normal)
                         .to_world(cosine_hemisphere({hash_to_float(hash_combine(i, 10 + 2 * k)),
                                                      hash_to_float(hash_combine(i, 11 + 2 * k))}));
      out.push_back(spawn_ray(sp.position, sp.geometric_normal, d, dmax));
    }
  }
  return out;
}

// Mrays/s of closest-hit queries on `rays` (best of `repeat`, all threads), and a checksum of
// the hits for comparing scenes.
struct Rate {
  double mrays = 0;
  std::vector<uint64_t> hits;
};
Rate trace(const RayScene& scene, const std::vector<Ray>& rays, int repeat) {
  Rate r;
  r.hits.assign(rays.size(), 0);
  for (int k = 0; k < repeat; ++k) {
    const auto t = Clock::now();
    tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.size(), 4096), [&](const tbb::blocked_range<size_t>& b) {
      for (size_t i = b.begin(); i < b.end(); ++i) {
        Hit h;
        r.hits[i] = scene.intersect(rays[i], &h) ? (uint64_t{h.object} << 32 | h.triangle) + 1 : 0;
      }
    });
    r.mrays = std::max(r.mrays, rays.size() / since(t) / 1e6);
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<size_t> sizes = {10000, 100000, 1000000};
  uint32_t rays = 64, threads = 0;
  int frames = 40;
  bool layouts = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&] { return i + 1 < argc ? std::string(argv[++i]) : (std::fprintf(stderr, "missing value\n"), std::exit(2), std::string()); };
    if (a == "--sizes") {
      sizes.clear();
      const std::string v = next();
      for (size_t p = 0; p < v.size();) {
        const size_t q = v.find(',', p);
        sizes.push_back(std::stoul(v.substr(p, q - p)));
        p = q == std::string::npos ? v.size() : q + 1;
      }
    } else if (a == "--rays") rays = std::stoul(next());
    else if (a == "--frames") frames = std::stoi(next());
    else if (a == "--threads") threads = std::stoul(next());
    else if (a == "--layouts") layouts = true;
    else return std::fprintf(stderr, "unknown argument %s\n", a.c_str()), 2;
  }
  tbb::task_arena arena(threads > 0 ? int(threads) : tbb::task_arena::automatic);
  bool ok = true;
  arena.execute([&] {
    EmbreeDevice device;
    if (layouts) {
      // Which objects are instances, against the flat scene, on the same rays (one table per size).
      for (size_t n : sizes) {
        const Scene scene = room(n);
        const RayScene flat(device, scene);
        const std::vector<Ray> probe = rays_of(flat, 1000000, 0.1f);
        const std::vector<std::pair<const char*, std::vector<uint32_t>>> configs = {
            {"flat", {}}, {"box", {4}}, {"floor", {0}}, {"box, 3 walls", {1, 2, 3, 4}}, {"all 5", {0, 1, 2, 3, 4}},
            {"box, static objects per BVH", {4}}};
        std::vector<std::unique_ptr<RayScene>> scenes;
        for (const auto& c : configs)
          scenes.push_back(std::make_unique<RayScene>(
              device, scene,
              RaySceneOptions{c.second, scenes.size() + 1 == configs.size() ? StaticLayout::kPerObject : StaticLayout::kOneBvh}));
        std::vector<double> best(configs.size(), 0);
        for (int round = 0; round < 3; ++round)
          for (size_t k = 0; k < configs.size(); ++k) best[k] = std::max(best[k], trace(*scenes[k], probe, 1).mrays);
        std::printf("| %zu elements: instances | Mrays/s | ratio to flat |\n|---|---|---|\n", n);
        for (size_t k = 0; k < configs.size(); ++k) std::printf("| %s | %.1f | %.3f |\n", configs[k].first, best[k], best[k] / best[0]);
      }
      return;
    }
    std::printf("| elements | triangles | flat Mrays/s | instanced (box) | ratio | instanced (box), static per object | ratio | mismatched hits | update (set_transform + commit) ms |\n|---|---|---|---|---|---|---|---|---|\n");
    for (size_t n : sizes) {
      const Scene scene = room(n);
      const float dmax = 0.1f;
      const RayScene flat(device, scene);
      RayScene one(device, scene, {{4}});
      RayScene several(device, scene, {{4}, StaticLayout::kPerObject});
      const std::vector<Ray> probe = rays_of(flat, 2000000, dmax);
      Rate f, o, s;
      for (int round = 0; round < 3; ++round) {  // interleaved, best of each
        const Rate a = trace(flat, probe, 1), b = trace(one, probe, 1), c = trace(several, probe, 1);
        if (a.mrays > f.mrays) f = a;
        if (b.mrays > o.mrays) o = b;
        if (c.mrays > s.mrays) s = c;
      }
      size_t mismatched = 0;
      for (size_t i = 0; i < probe.size(); ++i) mismatched += (o.hits[i] != f.hits[i]) + (s.hits[i] != f.hits[i]);
      if (mismatched > probe.size() / 10000) ok = false;
      double update = 1e30;
      for (int k = 0; k < 20; ++k) {
        const auto t = Clock::now();
        one.set_transform(4, pose(k));
        one.commit();
        update = std::min(update, since(t));
      }
      size_t vertices = 0;
      for (const SceneObject& ob : scene.objects) vertices += ob.mesh.positions.size();
      std::printf("| %zu | %zu | %.1f | %.1f | %.3f | %.1f | %.3f | %zu of %zu | %.3f |\n", vertices, scene.triangle_count(), f.mrays, o.mrays, o.mrays / f.mrays, s.mrays, s.mrays / f.mrays, mismatched,
                  2 * probe.size(), update * 1e3);
      std::fflush(stdout);
    }
    std::printf("\n| elements | static layout | recomputed per update (mean) | share | update ms (query + bake) | updates/s | update Mrays/s | from-scratch bake s | from-scratch build + bake s | scratch / update |\n|---|---|---|---|---|---|---|---|---|---|\n");
    for (size_t n : sizes)
    for (StaticLayout layout : {StaticLayout::kOneBvh, StaticLayout::kPerObject}) {
      const Scene scene = room(n);
      BakeSettings bake;
      bake.rays = rays;
      ObscuranceSettings obscurance;
      obscurance.dmax = 0.1f;
      obscurance.ambient = "analytic";
      RenderSettings render;
      render.sampler = "sobol";
      render.threads = threads;
      MovingObjectBake incremental(device, scene, bake, obscurance, render, {{4, pose(0)}}, layout);
      double total = 0, query = 0;
      uint64_t recomputed = 0, traced = 0;
      for (int k = 1; k <= frames; ++k) {
        incremental.move(4, pose(k));
        const auto t = Clock::now();
        const MovingObjectUpdate u = incremental.update();
        total += since(t);
        query += u.query_seconds;
        recomputed += u.recomputed.size();
        traced += u.rays;
      }
      const auto t = Clock::now();
      const MovingObjectBake scratch(device, scene, bake, obscurance, render, {{4, pose(frames)}}, layout);
      const double scratch_total = since(t);
      const BakeValues& a = incremental.values();
      const BakeValues& b = scratch.values();
      if (std::memcmp(a.obscurance.data(), b.obscurance.data(), a.size() * sizeof(Rgb)) != 0) {
        std::fprintf(stderr, "MISMATCH: incremental values differ from the from-scratch bake at %zu elements\n", n);
        ok = false;
      }
      const double mean = double(recomputed) / frames, per = total / frames;
      std::printf("| %zu | %s | %.0f | %.2f %% | %.2f (%.2f + %.2f) | %.1f | %.2f | %.3f | %.3f | %.0f |\n", a.size(),
                  layout == StaticLayout::kOneBvh ? "one BVH" : "per object", mean,
                  100.0 * mean / a.size(), per * 1e3, query / frames * 1e3, (total - query) / frames * 1e3, 1.0 / per,
                  traced / (total - query) / 1e6, scratch.initial_seconds(), scratch_total, scratch_total / per);
      std::fflush(stdout);
    }
  });
  if (!ok) std::fprintf(stderr, "validation FAILED\n");
  return ok ? 0 : 1;
}
