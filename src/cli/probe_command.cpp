// obscura probe SCENE --point --normal: the estimator at one surface point, as JSON.
#include <cmath>
#include <cstdio>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "cli/commands.h"
#include "cli/estimator_options.h"
#include "cli/number_options.h"
#include "cli/scene_setup.h"
#include "core/error.h"
#include "core/json_values.h"
#include "obscurance/estimator.h"
#include "render/render_job.h"
#include "sampling/sampler.h"

namespace obscura::cli {

namespace {

struct ProbeOptions {
  std::string scene, point, normal;
  std::optional<int> frame;
  uint32_t rays = 1024;
  EstimatorOptions estimator;
};

int run_probe(const ProbeOptions& o) {
  LoadedScene loaded = load_for_command(o.scene, o.frame);
  o.estimator.apply(loaded.obscurance, loaded.render);
  validate(loaded.obscurance);
  validate(loaded.render);
  print_warnings(o.estimator.warnings());
  if (o.rays == 0 || o.rays > kMaxObscuranceRays)  // the render's --obs-rays limit
    throw InputError("", "--rays", "must be between 1 and " + std::to_string(kMaxObscuranceRays));
  loaded.obscurance.rays = o.rays;
  const Vec3 p = parse_vec3(o.point, "--point");
  // Embree refuses (asserts on) ray origins beyond +-1.8e18.
  constexpr float kMaxCoordinate = 1e18f;
  if (!(std::abs(p.x) <= kMaxCoordinate && std::abs(p.y) <= kMaxCoordinate && std::abs(p.z) <= kMaxCoordinate))
    throw InputError("", "--point", "coordinates must lie within +-1e18");
  const Vec3 given = parse_vec3(o.normal, "--normal");
  // In double: a float's squared length overflows for components past 1e19 and underflows below 1e-19.
  const double nx = given.x, ny = given.y, nz = given.z, len = std::sqrt(nx * nx + ny * ny + nz * nz);
  if (!(len > 0)) throw InputError("", "--normal", "must not be zero");
  const Vec3 n(float(nx / len), float(ny / len), float(nz / len));
  EmbreeDevice device;
  const RayScene scene(device, loaded.scene);
  std::optional<LightShotAmbient> shot;  // --ambient lightshot/local (4.6, 8.3.2); VPLs are not used by the probe
  std::shared_ptr<const AmbientField> field;
  const AmbientTerm ambient = resolve_ambient(scene, loaded.obscurance, loaded.render.seed, &shot, &field);
  // The IA a render multiplies by at this point: the local term's value here, or the one IA.
  const Rgb ia = ambient.source == AmbientSource::kLocal && field ? field->at(p, n) : ambient.ambient_intensity;
  const float dmax = loaded.obscurance.dmax ? *loaded.obscurance.dmax : default_dmax(loaded.scene);
  const auto falloff = make_falloff(loaded.obscurance.rho);
  const auto sampler = make_sampler(loaded.render.sampler, o.rays, loaded.render.seed);
  const ObscuranceEstimator estimator(scene, *falloff, *sampler, dmax, loaded.obscurance.color_bleeding,
                                      ambient.average_reflectivity, nondiffuse_settings(loaded.obscurance));
  const ObscuranceEstimate e = estimator.estimate(p, n, n, 0, Dim::Obscurance);
  const nlohmann::json out = {{"W", to_json_array(e.w)},
                              {"stderr", to_json_array(e.standard_error())},
                              {"rays", e.rays},
                              {"traced", e.traced},
                              {"Rave", to_json_array(ambient.average_reflectivity)},
                              {"IA", to_json_array(ia)},
                              {"IA_source", ambient_source_name(ambient.source)},
                              {"IA_scene", to_json_array(ambient.ambient_intensity)},
                              {"dmax", dmax},
                              {"rho", loaded.obscurance.rho},
                              {"color_bleeding", loaded.obscurance.color_bleeding},
                              {"nondiffuse", loaded.obscurance.nondiffuse},
                              {"ambient", loaded.obscurance.ambient},
                              {"sampler", loaded.render.sampler}};
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}

}  // namespace

Command add_probe_command(CLI::App& app) {
  auto o = std::make_shared<ProbeOptions>();
  CLI::App* c = app.add_subcommand("probe", "Estimate the obscurance W at one surface point (prints JSON)");
  c->add_option("scene", o->scene, "Scene: builtin:NAME, a .json scene, or a mesh file")->required();
  add_frame_option(*c, o->frame);
  c->add_option("--point", o->point, "Surface point x,y,z")->required()->check(number_list({3}, "x,y,z"));
  c->add_option("--normal", o->normal, "Surface normal x,y,z (normalised for you)")
      ->required()
      ->check(number_list({3}, "x,y,z"));
  add_number(*c, "--rays", o->rays, "Obscurance rays (default 1024)");
  o->estimator.add_to(*c);
  return [o] { return run_probe(*o); };
}

}  // namespace obscura::cli
