// Plain settings structs for rendering, each readable from and writable to JSON so any run can be
// written out and replayed. Defaults are documented here and in the README.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/rgb.h"
#include "core/setting_origin.h"
#include "obscurance/nondiffuse.h"
#include "obscurance/sparse_grid.h"

namespace obscura {

struct ObscuranceSettings {
  uint32_t rays = 5;               // obscurance rays per hit (Nobs); the dissertation uses 5
  std::optional<float> dmax;       // unset: 0.4 x the largest extent of the scene's bounds (4.3)
  std::string rho = "sqrt";        // sqrt | exp | step | linear
  bool color_bleeding = true;      // eq. 4.1 (on) or eq. 3.1 (off)
  std::optional<Rgb> average_reflectivity;  // override Rave (eq. 3.4)
  std::optional<Rgb> ambient_intensity;     // override IA (eq. 3.3 / 4.2)
  // The ambient light arriving at an open point, instead of eq. 3.3 / 4.2 (scenes that are not
  // enclosures; mesh files without emitters get 0.5): IA is chosen per colour-bleeding mode so
  // that an open point's indirect light is R(P) x open_ambient in both (render/ambient_term.h).
  std::optional<Rgb> open_ambient;
  // Obscurance rays meeting mirrors, glass and translucent surfaces (6.2.2, obscurance/nondiffuse.h).
  std::string nondiffuse = "reflect-sum";   // reflect-distance | reflect-sum | ambient
  float translucent_occluder = 0.5f;        // R(Q) of a translucent occluder, as a fraction of Rave
  // The ambient term (4.6, 8.3.2): "analytic" (eq. 3.3/3.4/4.2 from areas), "lightshot" (one IA
  // measured from paths shot from the lights, render/ambient_field.h) or "local" (IA per region
  // and orientation from the same paths); explicit Rave / IA overrides win over all three. The
  // default is "local": against converged path tracing it is the only one close to the truth
  // (bench/RESULTS.md, issue 11); scenes without lights fall back to the analytic or open term.
  std::string ambient = "local";
  uint32_t ambient_cells = 16;  // "local": grid cells along the scene's largest extent
  // Light paths shot; unset: as many as bring the estimate's relative standard error (of the
  // light-shot IA, and of the local cells' light with "local") to lightshot_error.
  std::optional<uint32_t> lightshot_paths;
  float lightshot_error = 0.01f;
  // Important secondary reflectors (4.4): virtual point lights from the light-shot first hits add
  // the first bounce at every visible distance, and IA keeps only the later bounces (obscurance
  // integrator only).
  bool expand_direct = false;
  uint32_t vpls = 256;
  // VPLs visited per shading point: a systematic subset (every vpls / vpl_samples-th, from a
  // hashed start) weighted so its expectation is the sum over all; 0 = every VPL.
  uint32_t vpl_samples = 32;
  // Adaptive sampling (8.3.1): when set, `rays` is the batch size and batches stop once the
  // standard error of W is below target_error, or before max_rays would be passed.
  std::optional<float> target_error;
  uint32_t max_rays = 256;
  // Sparse sampling (8.3.1, obscurance integrator, not with target_error): first-hit W estimated
  // on a quadtree of pixels and interpolated between them (render/pixel_obscurance_cache.h).
  std::optional<SparseSettings> sparse;
};

struct RenderSettings {
  std::string integrator = "obscurance";  // obscurance | pathtrace | ao
  uint32_t width = 800, height = 600;
  uint32_t spp = 8;                 // primary samples per pixel
  std::string sampler = "halton";   // random | systematic | stratified | halton | sobol | r2
  uint64_t seed = 0;
  uint32_t threads = 0;             // 0 = all cores
  uint32_t max_depth = 6;           // specular recursion depth of the obscurance integrator (6.1)
  uint32_t max_path_length = 256;   // path tracer's safety cap; Russian roulette ends paths first
  float ao_distance = 0;            // ao integrator's maxdistance; 0 = use dmax
};

// Strict: unknown keys throw InputError naming `file` and the key path under `path`.
void read_settings(const nlohmann::json& j, const std::string& path, const std::string& file, ObscuranceSettings& s);
void read_settings(const nlohmann::json& j, const std::string& path, const std::string& file, RenderSettings& s);
nlohmann::json to_json(const ObscuranceSettings& s);
nlohmann::json to_json(const RenderSettings& s);

// The ambient terms of ObscuranceSettings::ambient (4.6, 8.3.2): "analytic", "lightshot", "local".
std::vector<std::string> ambient_mode_names();

// The estimator's view of the non-diffuse settings (the policy name parsed; throws InputError).
NonDiffuseSettings nondiffuse_settings(const ObscuranceSettings& s);

// Limits beyond which a setting is refused rather than attempted.
inline constexpr uint32_t kMaxObscuranceRays = 1u << 20;  // rays per hit (and per adaptive batch)
inline constexpr uint32_t kMaxThreads = 1024;             // Embree's thread pool crashes at 10^5
inline constexpr uint32_t kMaxAmbientCells = 48;  // 48^3 cells x 6 bins x 136 bytes while measuring: 90 MB
inline constexpr uint32_t kMaxImageSide = 32768;
inline constexpr uint64_t kMaxImagePixels = uint64_t{1} << 28;  // 16384^2: six float AOVs take 19 GB

// Validates ranges (spp > 0, dmax > 0, finite colours, names known); throws InputError naming the
// setting where `origin` says it was given: the scene file and key, or the command-line option.
// The command line checks its values with the same functions as the scene files' blocks.
void validate(const ObscuranceSettings& s, const SettingOrigin& origin = {});
void validate(const RenderSettings& s, const SettingOrigin& origin = {});
// Values that are allowed but probably not meant (Rave above 1), one line each for warnings.
std::vector<std::string> doubtful_settings(const ObscuranceSettings& s, const SettingOrigin& origin = {});

}  // namespace obscura
