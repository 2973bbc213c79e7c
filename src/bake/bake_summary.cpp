#include "bake/bake_summary.h"

#include "core/json_values.h"

namespace obscura {

nlohmann::json bake_summary(const BakeResult& r, const Scene& scene, double build_seconds,
                            const std::vector<std::string>& outputs) {
  const BakeElements& elements = r.elements;
  const nlohmann::json& bake = r.settings["bake"];
  nlohmann::json summary = {
      {"scene", scene.source},
      {"target", bake["target"]},
      {"elements", elements.elements.size()},
      {"invalid_elements", r.invalid},
      {"resumed_elements", r.stats.resumed_elements},
      {"rays", r.stats.rays},
      {"seconds", r.stats.seconds},
      {"cpu_seconds", r.stats.cpu_seconds},
      {"build_seconds", build_seconds},
      {"mrays_per_s", r.stats.seconds > 0 ? r.stats.rays / r.stats.seconds / 1e6 : 0.0},
      {"triangles", scene.triangle_count()},
      {"dmax", r.dmax},
      {"Rave", to_json_array(r.ambient.average_reflectivity)},
      {"IA", to_json_array(r.ambient.ambient_intensity)},
      {"IA_source", ambient_source_name(r.ambient.source)},
      {"outputs", outputs},
      {"settings", r.settings}};
  if (!r.ambient_field.is_null()) summary["ambient_field"] = r.ambient_field;
  if (r.adaptive) {
    const RayQuantiles& q = *r.adaptive;
    summary["adaptive"] = {{"target_error", bake["adaptive"]["target_error"]},
                           {"batch_rays", bake["rays"]},
                           {"max_rays", bake["adaptive"]["max_rays"]},
                           {"mean_rays", q.mean},
                           {"p10_rays", q.p10},
                           {"p50_rays", q.p50},
                           {"p90_rays", q.p90},
                           {"max_used", q.max}};
  }
  if (r.sparse) {
    summary["sparse"] = r.sparse->to_json();
    summary["sparse"]["dense_rays"] = r.sparse_dense_rays;
  }
  if (r.lightmap)
    summary["atlas"] = {{"width", elements.atlas.width},
                        {"height", elements.atlas.height},
                        {"charts", elements.atlas.chart_count},
                        {"texels_per_unit", elements.atlas.texels_per_unit},
                        {"generated", elements.atlas.generated},
                        {"texels", elements.texels.size()}};
  return summary;
}

}  // namespace obscura
