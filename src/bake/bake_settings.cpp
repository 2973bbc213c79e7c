#include "bake/bake_settings.h"

#include <cmath>

#include "core/error.h"

namespace obscura {

namespace {

struct TargetKind {
  const char* name;
  BakeTarget target;
};

// The one table of bake targets.
constexpr TargetKind kTargets[] = {
    {"vertex", BakeTarget::Vertex},
    {"patch", BakeTarget::Patch},
    {"atlas", BakeTarget::Atlas},
};

}  // namespace

BakeTarget parse_bake_target(const std::string& name, const std::string& option) {
  std::string names;
  for (const TargetKind& k : kTargets) {
    if (name == k.name) return k.target;
    names += std::string(names.empty() ? "" : ", ") + k.name;
  }
  throw InputError("", option, "unknown bake target '" + name + "' (choose " + names + ")");
}

const char* bake_target_name(BakeTarget target) {
  for (const TargetKind& k : kTargets)
    if (k.target == target) return k.name;
  return "?";
}

std::vector<std::string> bake_target_names() {
  std::vector<std::string> names;
  for (const TargetKind& k : kTargets) names.emplace_back(k.name);
  return names;
}

float default_patch_size(const Bounds3& bounds) {
  const float extent = max_component(bounds.diagonal());
  return extent > 0 && std::isfinite(extent) ? extent / 32 : 1.0f;
}

nlohmann::json to_json(const BakeSettings& s) {
  nlohmann::json j = {{"target", bake_target_name(s.target)}, {"rays", s.rays}, {"ao", s.ao}};
  if (!s.objects.empty()) j["objects"] = s.objects;
  if (s.target_error) j["adaptive"] = {{"target_error", *s.target_error}, {"max_rays", s.max_rays}};
  if (s.sparse) j["sparse"] = to_json(*s.sparse);
  if (s.target == BakeTarget::Patch) j["patch_size"] = s.patch_size;
  if (s.target == BakeTarget::Atlas) {
    j["texels_per_unit"] = s.atlas.texels_per_unit;
    j["resolution"] = s.atlas.resolution;
    j["padding"] = s.atlas.padding;
    j["uv_set"] = s.atlas.uv_set;
    j["invalid_probe_rays"] = s.invalid_probe_rays;
  }
  return j;
}

void validate(const BakeSettings& s) {
  if (s.rays == 0 || s.rays > kMaxBakeRays)
    throw InputError("", "--rays", "must be between 1 and " + std::to_string(kMaxBakeRays) + " rays per element");
  // 0 is "the default" (resolve_bake_defaults), so the command refuses an explicit 0 itself.
  if (!(s.patch_size >= 0) || !std::isfinite(s.patch_size)) throw InputError("", "--patch-size", "must be a positive length");
  if (s.atlas.padding < 0 || s.atlas.padding > 64) throw InputError("", "--padding", "must be between 0 and 64 texels");
  if (!(s.atlas.texels_per_unit >= 0) || !std::isfinite(s.atlas.texels_per_unit))
    throw InputError("", "--texels-per-unit", "must be a positive number");
  if (s.atlas.texels_per_unit > 0 && s.atlas.resolution != 0)
    throw InputError("", "--resolution", "give either --resolution or --texels-per-unit, not both");
  if (s.atlas.resolution < 0 || s.atlas.resolution > 16384 ||
      (s.target == BakeTarget::Atlas && s.atlas.texels_per_unit == 0 && s.atlas.resolution == 0))
    throw InputError("", "--resolution", "must be between 1 and 16384");
  if (s.invalid_probe_rays > kMaxProbeRays)
    throw InputError("", "--invalid-probe-rays", "at most " + std::to_string(kMaxProbeRays) + " (0: no probe)");
  if (s.target_error) {
    if (s.target == BakeTarget::Patch)
      throw InputError("", "--adaptive", "adaptive sampling is for vertex and atlas bakes (patches share rays out by area)");
    if (!(*s.target_error > 0) || !std::isfinite(*s.target_error))
      throw InputError("", "--target-error", "must be a positive number");
    if (s.max_rays < s.rays) throw InputError("", "--max-rays", "must be at least --rays (the batch size)");
    if (s.max_rays > kMaxBakeAdaptiveRays)
      throw InputError("", "--max-rays", "at most " + std::to_string(kMaxBakeAdaptiveRays) + " rays per element");
  }
  if (s.sparse) {
    if (s.target != BakeTarget::Atlas)
      throw InputError("", "--sparse",
                       std::string("sparse sampling interpolates over a lightmap's texel grid: use --target atlas (not ") +
                           bake_target_name(s.target) + ")");
    if (s.target_error) throw InputError("", "--sparse", "sparse and adaptive sampling do not combine");
    if (s.ao) throw InputError("", "--sparse", "--ao is not interpolated yet; bake it without --sparse");
    validate(*s.sparse);
  }
  if (s.atlas.uv_set != "auto" && s.atlas.uv_set != "0" && s.atlas.uv_set != "1")
    throw InputError("", "--uv-set", "use auto, 0 or 1");
}

}  // namespace obscura
