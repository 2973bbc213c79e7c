#include "bake/bake_preview.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>

#include "render/pinhole_camera.h"
#include "sampling/hash.h"

namespace obscura {

namespace {

// Element index of the patch holding barycentrics (b1, b2) of a triangle (patch target).
size_t patch_index(const BakeElements& elements, uint32_t object, uint32_t triangle, float b1, float b2) {
  const size_t first = elements.first_patch[object][triangle];
  const uint32_t n = elements.subdivision[object][triangle];
  const float u = std::clamp(b1, 0.0f, 1.0f) * n, v = std::clamp(b2, 0.0f, 1.0f) * n;
  uint32_t i = std::min<uint32_t>(static_cast<uint32_t>(u), n - 1);
  uint32_t j = std::min<uint32_t>(static_cast<uint32_t>(v), n - 1 - i);
  const bool inverted = (u - i) + (v - j) > 1 && i + j + 1 < n;
  // Row i holds n - i upright and n - i - 1 inverted patches, interleaved; rows before it
  // hold i (2n - i) patches.
  return first + size_t(i) * (2 * size_t(n) - i) + 2 * size_t(j) + (inverted ? 1 : 0);
}

}  // namespace

Rgb baked_value_at(const BakeElements& elements, const BakeValues& values, const Scene& scene, uint32_t object,
                   uint32_t triangle, float b1, float b2) {
  if (elements.target == BakeTarget::Patch) return values.obscurance[patch_index(elements, object, triangle, b1, b2)];
  const TriangleMesh& mesh = scene.objects[object].mesh;
  const size_t first = elements.first_of_object[object];
  const uint32_t* tri = &mesh.indices[3 * size_t(triangle)];
  return values.obscurance[first + tri[0]] * (1 - b1 - b2) + values.obscurance[first + tri[1]] * b1 +
         values.obscurance[first + tri[2]] * b2;
}

Rgb lightmap_lookup(const Image& lightmap, const std::string& layer_name, Vec2 uv) {
  const ImageLayer* layer = lightmap.find(layer_name);
  if (!layer || lightmap.width == 0) return Rgb(0.0f);
  const float x = std::clamp(uv.x * lightmap.width - 0.5f, 0.0f, lightmap.width - 1.0f);
  const float y = std::clamp((1 - uv.y) * lightmap.height - 0.5f, 0.0f, lightmap.height - 1.0f);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const int x1 = std::min(x0 + 1, lightmap.width - 1), y1 = std::min(y0 + 1, lightmap.height - 1);
  const float fx = x - x0, fy = y - y0;
  const auto at = [&](int px, int py) { return layer->pixels[size_t(py) * lightmap.width + px]; };
  return (at(x0, y0) * (1 - fx) + at(x1, y0) * fx) * (1 - fy) + (at(x0, y1) * (1 - fx) + at(x1, y1) * fx) * fy;
}

Image render_bake_preview(const RayScene& scene, const Camera& camera, uint32_t width, uint32_t height,
                          const BakeElements& elements, const BakeValues& values, const Image* lightmap,
                          uint32_t threads) {
  const PinholeCamera pinhole(camera, width, height);
  Image image(static_cast<int>(width), static_cast<int>(height));
  ImageLayer& out = image.add_layer("obscurance");
  constexpr int kSamples = 4;
  const auto shade = [&](const Ray& ray) -> Rgb {
    Hit hit;
    if (!scene.intersect(ray, &hit) || !elements.baked_object[hit.object]) return Rgb(0.0f);
    if (elements.target != BakeTarget::Atlas)
      return baked_value_at(elements, values, scene.scene(), hit.object, hit.triangle, hit.b1, hit.b2);
    if (!lightmap) return Rgb(0.0f);
    const auto& uvs = elements.atlas.corner_uvs[hit.object];
    const size_t t = 3 * size_t(hit.triangle);
    const Vec2 uv = uvs[t] * (1 - hit.b1 - hit.b2) + uvs[t + 1] * hit.b1 + uvs[t + 2] * hit.b2;
    return lightmap_lookup(*lightmap, "obscurance", uv);
  };
  tbb::task_arena arena(threads > 0 ? static_cast<int>(threads) : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<uint32_t>(0, height), [&](const tbb::blocked_range<uint32_t>& rows) {
      for (uint32_t y = rows.begin(); y != rows.end(); ++y) {
        for (uint32_t x = 0; x < width; ++x) {
          Rgb sum(0.0f);
          for (int s = 0; s < kSamples; ++s) {
            const uint64_t h = hash_combine(uint64_t(y) * width + x, s);
            sum += shade(pinhole.generate(x + hash_to_float(h), y + hash_to_float(mix64(h))));
          }
          out.pixels[size_t(y) * width + x] = sum * (1.0f / kSamples);
        }
      }
    });
  });
  return image;
}

}  // namespace obscura
