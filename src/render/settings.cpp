#include "render/settings.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "core/error.h"
#include "core/json_keys.h"
#include "core/json_values.h"
#include "obscurance/falloff.h"
#include "obscurance/nondiffuse.h"
#include "render/integrator.h"
#include "sampling/sampler.h"

namespace obscura {

namespace {

template <typename T>
T get(const nlohmann::json& j, const std::string& key, const std::string& path, const std::string& file) {
  if constexpr (std::is_unsigned_v<T> && !std::is_same_v<T, bool>) {
    if (const std::optional<T> v = json_unsigned<T>(j.at(key))) return *v;
    throw InputError(file, "key " + path + "/" + key,
                     "must be a whole number from 0 to " + std::to_string(std::numeric_limits<T>::max()));
  } else {
    try {
      return j.at(key).get<T>();
    } catch (const nlohmann::json::exception&) {
      throw InputError(file, "key " + path + "/" + key, "wrong type");
    }
  }
}

Rgb get_rgb(const nlohmann::json& j, const std::string& key, const std::string& path, const std::string& file) {
  const nlohmann::json& v = j.at(key);
  const bool scalar = v.is_number();
  if (!scalar && (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number()))
    throw InputError(file, "key " + path + "/" + key, "expected a number or [r, g, b]");
  // One check for both spellings, in double, before narrowing: a number beyond float's range
  // would become an infinity (the settings fuzzer's 7.7e46 Rave was accepted as a scalar).
  Rgb c;
  for (int i = 0; i < 3; ++i) {
    const double d = (scalar ? v : v[i]).get<double>();
    if (!(d >= 0 && d <= std::numeric_limits<float>::max()))
      throw InputError(file, "key " + path + "/" + key, "colour components must be finite and >= 0");
    c[i] = static_cast<float>(d);
  }
  return c;
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

void read_settings(const nlohmann::json& j, const std::string& path, const std::string& file, ObscuranceSettings& s) {
  check_known_keys(j, path,
                   {"rays", "dmax", "rho", "color_bleeding", "average_reflectivity", "ambient_intensity", "open_ambient", "nondiffuse",
                    "translucent_occluder", "ambient", "ambient_cells", "lightshot_paths", "lightshot_error", "expand_direct", "vpls", "vpl_samples", "target_error",
                    "max_rays", "sparse"},
                   file);
  if (j.contains("rays")) s.rays = get<uint32_t>(j, "rays", path, file);
  if (j.contains("dmax")) s.dmax = get<float>(j, "dmax", path, file);
  if (j.contains("rho")) s.rho = get<std::string>(j, "rho", path, file);
  if (j.contains("color_bleeding")) s.color_bleeding = get<bool>(j, "color_bleeding", path, file);
  if (j.contains("average_reflectivity")) s.average_reflectivity = get_rgb(j, "average_reflectivity", path, file);
  if (j.contains("ambient_intensity")) s.ambient_intensity = get_rgb(j, "ambient_intensity", path, file);
  if (j.contains("open_ambient")) s.open_ambient = get_rgb(j, "open_ambient", path, file);
  if (j.contains("nondiffuse")) s.nondiffuse = get<std::string>(j, "nondiffuse", path, file);
  if (j.contains("translucent_occluder")) s.translucent_occluder = get<float>(j, "translucent_occluder", path, file);
  if (j.contains("ambient")) s.ambient = get<std::string>(j, "ambient", path, file);
  if (j.contains("ambient_cells")) s.ambient_cells = get<uint32_t>(j, "ambient_cells", path, file);
  if (j.contains("lightshot_paths")) s.lightshot_paths = get<uint32_t>(j, "lightshot_paths", path, file);
  if (j.contains("lightshot_error")) s.lightshot_error = get<float>(j, "lightshot_error", path, file);
  if (j.contains("expand_direct")) s.expand_direct = get<bool>(j, "expand_direct", path, file);
  if (j.contains("vpls")) s.vpls = get<uint32_t>(j, "vpls", path, file);
  if (j.contains("vpl_samples")) s.vpl_samples = get<uint32_t>(j, "vpl_samples", path, file);
  if (j.contains("target_error")) s.target_error = get<float>(j, "target_error", path, file);
  if (j.contains("max_rays")) s.max_rays = get<uint32_t>(j, "max_rays", path, file);
  if (j.contains("sparse")) {
    // true: the default tolerances; false: dense; an object: the tolerances it gives.
    if (j.at("sparse").is_boolean()) s.sparse = j.at("sparse").get<bool>() ? std::optional<SparseSettings>(SparseSettings{}) : std::nullopt;
    else read_settings(j.at("sparse"), path + "/sparse", file, s.sparse.emplace());
  }
}

void read_settings(const nlohmann::json& j, const std::string& path, const std::string& file, RenderSettings& s) {
  check_known_keys(j, path,
                   {"integrator", "width", "height", "spp", "sampler", "seed", "threads", "max_depth", "max_path_length",
                    "ao_distance"},
                   file);
  if (j.contains("integrator")) s.integrator = get<std::string>(j, "integrator", path, file);
  if (j.contains("width")) s.width = get<uint32_t>(j, "width", path, file);
  if (j.contains("height")) s.height = get<uint32_t>(j, "height", path, file);
  if (j.contains("spp")) s.spp = get<uint32_t>(j, "spp", path, file);
  if (j.contains("sampler")) s.sampler = get<std::string>(j, "sampler", path, file);
  if (j.contains("seed")) s.seed = get<uint64_t>(j, "seed", path, file);
  if (j.contains("threads")) s.threads = get<uint32_t>(j, "threads", path, file);
  if (j.contains("max_depth")) s.max_depth = get<uint32_t>(j, "max_depth", path, file);
  if (j.contains("max_path_length")) s.max_path_length = get<uint32_t>(j, "max_path_length", path, file);
  if (j.contains("ao_distance")) s.ao_distance = get<float>(j, "ao_distance", path, file);
}

nlohmann::json to_json(const ObscuranceSettings& s) {
  nlohmann::json j = {{"rays", s.rays}, {"rho", s.rho}, {"color_bleeding", s.color_bleeding}};
  if (s.dmax) j["dmax"] = *s.dmax;
  if (s.average_reflectivity) j["average_reflectivity"] = to_json_array(*s.average_reflectivity);
  if (s.ambient_intensity) j["ambient_intensity"] = to_json_array(*s.ambient_intensity);
  if (s.open_ambient) j["open_ambient"] = to_json_array(*s.open_ambient);
  j["nondiffuse"] = s.nondiffuse;
  j["translucent_occluder"] = s.translucent_occluder;
  j["ambient"] = s.ambient;
  j["ambient_cells"] = s.ambient_cells;
  if (s.lightshot_paths) j["lightshot_paths"] = *s.lightshot_paths;
  j["lightshot_error"] = s.lightshot_error;
  j["expand_direct"] = s.expand_direct;
  j["vpls"] = s.vpls;
  j["vpl_samples"] = s.vpl_samples;
  if (s.target_error) j["target_error"] = *s.target_error, j["max_rays"] = s.max_rays;
  if (s.sparse) j["sparse"] = to_json(*s.sparse);
  return j;
}

nlohmann::json to_json(const RenderSettings& s) {
  return {{"integrator", s.integrator}, {"width", s.width},     {"height", s.height},
          {"spp", s.spp},               {"sampler", s.sampler}, {"seed", s.seed},
          {"threads", s.threads},       {"max_depth", s.max_depth}, {"max_path_length", s.max_path_length},
          {"ao_distance", s.ao_distance}};
}

std::vector<std::string> ambient_mode_names() { return {"analytic", "lightshot", "local"}; }

NonDiffuseSettings nondiffuse_settings(const ObscuranceSettings& s) {
  NonDiffuseSettings n;
  n.policy = parse_nondiffuse_policy(s.nondiffuse);
  n.translucent_occluder = s.translucent_occluder;
  return n;
}

namespace {

// `value` must be one of `names` (a registry's).
void check_name(const std::string& value, const std::vector<std::string>& names, const std::string& what,
                const std::string& key, const std::string& option, const SettingOrigin& origin) {
  if (std::find(names.begin(), names.end(), value) == names.end())
    throw origin.error(key, option, "unknown " + what + " '" + value + "' (choose " + join(names) + ")");
}

void check_colour(const std::optional<Rgb>& c, const std::string& key, const std::string& option,
                  const SettingOrigin& origin) {
  if (c && !(c->is_finite() && c->r >= 0 && c->g >= 0 && c->b >= 0))
    throw origin.error(key, option, "colour components must be finite and >= 0");
}

}  // namespace

void validate(const ObscuranceSettings& s, const SettingOrigin& origin) {
  if (s.rays == 0 || s.rays > kMaxObscuranceRays)
    throw origin.error("rays", "obs-rays", "must be between 1 and " + std::to_string(kMaxObscuranceRays));
  if (s.dmax && !(std::isfinite(*s.dmax) && *s.dmax > 0)) throw origin.error("dmax", "dmax", "must be a positive number");
  check_name(s.rho, falloff_names(), "falloff", "rho", "rho", origin);
  check_name(s.nondiffuse, nondiffuse_policy_names(), "non-diffuse policy", "nondiffuse", "nondiffuse", origin);
  check_colour(s.average_reflectivity, "average_reflectivity", "average-reflectivity", origin);
  check_colour(s.ambient_intensity, "ambient_intensity", "ambient-intensity", origin);
  if (!(s.translucent_occluder >= 0 && s.translucent_occluder <= 1))
    throw origin.error("translucent_occluder", "translucent-occluder", "must be in [0, 1] (0 = black, 1 = Rave)");
  check_name(s.ambient, ambient_mode_names(), "ambient term", "ambient", "ambient", origin);
  if (s.lightshot_paths && *s.lightshot_paths == 0)
    throw origin.error("lightshot_paths", "lightshot-paths", "must be at least 1");
  if (!(s.lightshot_error > 0 && s.lightshot_error < 1))
    throw origin.error("lightshot_error", "lightshot-error", "must be in (0, 1): a relative standard error");
  if (s.ambient_cells == 0 || s.ambient_cells > kMaxAmbientCells)
    throw origin.error("ambient_cells", "ambient-cells", "must be between 1 and " + std::to_string(kMaxAmbientCells));
  if (s.vpls == 0) throw origin.error("vpls", "vpls", "must be at least 1");
  if (s.target_error && !(std::isfinite(*s.target_error) && *s.target_error > 0))
    throw origin.error("target_error", "target-error", "must be a positive number");
  if (s.target_error && s.max_rays < s.rays)
    throw origin.error("max_rays", "max-rays",
                       "must be at least the batch size (" + origin.name("rays", "obs-rays") + ", " +
                           std::to_string(s.rays) + ")");
  if (s.target_error && s.max_rays / s.rays > 1u << 20)
    throw origin.error("max_rays", "max-rays", "at most 2^20 batches per hit");
  if (s.sparse) validate(*s.sparse, origin.nested("sparse", origin.option_prefix + "sparse-"));
  if (s.sparse && s.target_error)
    throw origin.error("sparse", "sparse",
                       "sparse and adaptive sampling do not combine (the cache holds one fixed-ray W per pixel)");
}

std::vector<std::string> doubtful_settings(const ObscuranceSettings& s, const SettingOrigin& origin) {
  std::vector<std::string> lines;
  if (s.average_reflectivity && s.average_reflectivity->max_component() > 1)
    lines.push_back(origin.name("average_reflectivity", "average-reflectivity") +
                    ": a reflectivity above 1 reflects more light than it receives; IA's series 1 / (1 - Rave) "
                    "(eq. 4.2) is then computed with Rave clamped below 1, and open directions weigh more than 1");
  return lines;
}

void validate(const RenderSettings& s, const SettingOrigin& origin) {
  check_name(s.integrator, integrator_names(), "integrator", "integrator", "integrator", origin);
  for (const auto& [key, value] : {std::pair<const char*, uint32_t>{"width", s.width}, {"height", s.height}})
    if (value == 0 || value > kMaxImageSide)
      throw origin.error(key, key, "must be between 1 and " + std::to_string(kMaxImageSide));
  if (uint64_t(s.width) * s.height > kMaxImagePixels)
    throw origin.error("width", "width",
                       std::to_string(s.width) + " x " + std::to_string(s.height) + " is more than " +
                           std::to_string(kMaxImagePixels) + " pixels (about 20 GB of AOVs)");
  if (s.spp == 0) throw origin.error("spp", "spp", "must be at least 1");
  check_name(s.sampler, sampler_names(), "sampler", "sampler", "sampler", origin);
  if (s.threads > kMaxThreads)
    throw origin.error("threads", "threads", "at most " + std::to_string(kMaxThreads) + " (0: all cores)");
  if (s.max_depth == 0 || s.max_depth > 1024) throw origin.error("max_depth", "max-depth", "must be between 1 and 1024");
  if (s.max_path_length == 0 || s.max_path_length > 65536)
    throw origin.error("max_path_length", "max-depth", "must be between 1 and 65536");
  if (!(s.ao_distance >= 0)) throw origin.error("ao_distance", "ao-distance", "must be >= 0 (0: dmax)");
}

}  // namespace obscura
