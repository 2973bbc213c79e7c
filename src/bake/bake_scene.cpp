#include "bake/bake_scene.h"

#include <algorithm>

#include "bake/bake_checkpoint.h"
#include "bake/bake_export.h"
#include "bake/sparse_atlas_bake.h"

namespace obscura {

void use_bake_sampler_default(const Scene& scene, RenderSettings& render) {
  const nlohmann::json& s = scene.settings;
  const bool named = s.is_object() && s.contains("render") && s["render"].is_object() && s["render"].contains("sampler");
  if (!named) render.sampler = kDefaultBakeSampler;
}

void resolve_bake_defaults(const Scene& scene, BakeSettings& bake) {
  if (bake.patch_size == 0) bake.patch_size = default_patch_size(scene.shared_bounds());
  if (bake.atlas.texels_per_unit == 0 && bake.atlas.resolution == 0) bake.atlas.resolution = kDefaultAtlasResolution;
}

RayQuantiles ray_quantiles(std::vector<uint32_t> rays) {
  RayQuantiles q;
  if (rays.empty()) return q;
  std::sort(rays.begin(), rays.end());
  const auto at = [&](double f) { return rays[size_t(f * double(rays.size() - 1))]; };
  double sum = 0;
  for (uint32_t r : rays) sum += r;
  q.mean = sum / double(rays.size());
  q.p10 = at(0.1), q.p50 = at(0.5), q.p90 = at(0.9), q.max = rays.back();
  return q;
}

BakeResult bake_scene(const RayScene& scene, const BakeRequest& request, BakeElements elements_in, Progress* progress) {
  const BakeSettings& bake = request.bake;
  validate(request.obscurance);
  validate(request.render);
  validate(bake);
  BakeResult result;
  result.elements = std::move(elements_in);
  const BakeElements& elements = result.elements;
  const Baker baker(scene, elements, bake, request.obscurance, request.render);
  result.dmax = baker.dmax();
  result.ambient = baker.ambient();

  nlohmann::json obscurance_json = to_json(request.obscurance);
  obscurance_json.erase("rays");  // render's rays per hit; a bake's are settings.bake.rays
  result.settings = {{"bake", to_json(bake)},
                     {"obscurance", obscurance_json},
                     {"sampler", request.render.sampler},
                     {"seed", request.render.seed},
                     {"dmax", baker.dmax()}};

  std::vector<uint8_t> sparse_kind;  // per element, with --sparse
  if (bake.sparse) {
    SparseBakeResult r = run_sparse_atlas_bake(baker, elements, *bake.sparse, request.render.seed,
                                               request.render.threads, result.values, progress);
    result.stats = r.run;
    result.sparse = r.sparse;
    result.sparse_dense_rays = r.probe_rays + uint64_t(elements.elements.size() - elements.unusable) * bake.rays;
    sparse_kind = std::move(r.kind);
  } else {
    BakeJobOptions job = request.job;
    job.threads = request.render.threads;
    job.fingerprint = bake_fingerprint(scene.scene(), result.settings, elements);
    result.stats = run_bake(baker, result.values, job, progress);
  }

  baker.fill_ambient(result.values);
  if (const AmbientField* field = baker.ambient_field()) result.ambient_field = field->to_json();
  for (uint8_t v : result.values.valid) result.invalid += v ? 0 : 1;
  if (bake.target == BakeTarget::Atlas) result.invalid -= std::min(result.invalid, elements.unusable);
  if (bake.target_error) result.adaptive = ray_quantiles(result.values.rays);
  if (bake.target == BakeTarget::Atlas) {
    result.lightmap = lightmap_image(elements, result.values, bake.atlas.padding);
    if (bake.sparse) {  // texels estimated (1, 3) or interpolated (2)
      ImageLayer& kind = result.lightmap->add_layer("sparse");
      for (size_t i = 0; i < elements.texels.size(); ++i)
        kind.pixels[size_t(elements.texels[i].y) * result.lightmap->width + elements.texels[i].x] =
            Rgb(float(sparse_kind[i]));
    }
  }
  return result;
}

}  // namespace obscura
