// Whole renders of the non-diffuse features: the same image on one and two threads for the demo
// scenes (mirror, glass, wax, mixed lobes, alpha-cut leaves, light shooting with VPLs), and the
// new settings read back from their JSON.
#include <gtest/gtest.h>

#include <cmath>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "core/error.h"
#include "render/render_job.h"
#include "geometry/primitives.h"
#include "scene/scene_loader.h"
#include "support/analytic_scenes.h"
#include "support/closed_forms.h"

namespace obscura {
namespace {

TEST(NonDiffuseRender, SameImageOnOneAndTwoThreads) {
  struct Case {
    const char* scene;
    const char* policy;
    bool lightshot;
  };
  for (const Case c : {Case{"builtin:kitchen-vase-mixed", "reflect-sum", false},
                       Case{"builtin:kitchen-vase-glass", "reflect-distance", false},
                       Case{"builtin:plant", "ambient", false}, Case{"builtin:cornell-aimed", "reflect-sum", true}}) {
    const Scene scene = load_scene(c.scene);
    EmbreeDevice device;
    const RayScene rs(device, scene);
    ObscuranceSettings obs;
    obs.nondiffuse = c.policy;
    if (c.lightshot) {
      obs.ambient = "lightshot";
      obs.expand_direct = true;
      obs.lightshot_paths = 2000;
      obs.vpls = 32;
    }
    RenderSettings r;
    r.width = 32;
    r.height = 24;
    r.spp = 2;
    r.seed = 5;
    r.threads = 1;
    const RenderResult one = render_image(rs, *scene.camera, r, obs, nullptr);
    r.threads = 2;
    const RenderResult two = render_image(rs, *scene.camera, r, obs, nullptr);
    for (size_t l = 0; l < one.image.layers.size(); ++l)
      EXPECT_TRUE(one.image.layers[l].pixels == two.image.layers[l].pixels) << c.scene << " " << one.image.layers[l].name;
    EXPECT_TRUE(one.lightshot.has_value()) << c.scene << ": the default local term shoots from the lights too";
    if (c.lightshot) {
      // First hits of the first 32 paths; paths that leave through the open front make none.
      EXPECT_LE(one.lightshot->vpls.size(), 32u);
      EXPECT_GT(one.lightshot->vpls.size(), 16u);
      // The VPLs carry the first bounce, so the measured IA counts the third and later arrivals.
      ASSERT_TRUE(one.ambient_field);
      EXPECT_EQ(one.ambient_field->settings().min_bounce, 3u);
      EXPECT_EQ(one.ambient_intensity, one.ambient_field->global());
    }
  }
}

// Mean and standard error over the pixels of one channel of a layer (independent estimates).
std::pair<double, double> mean_and_error(const ImageLayer& layer, int channel) {
  double sum = 0, sum2 = 0;
  for (const Rgb& p : layer.pixels) sum += p[channel], sum2 += double(p[channel]) * p[channel];
  const double n = layer.pixels.size(), mean = sum / n;
  return {mean, std::sqrt(std::max(0.0, sum2 / n - mean * mean) / (n - 1))};
}

// A leaf card (6.2.3) between a plane above its front at height h_f and a floor below its back
// at depth h_b, no lights, IA = 1: the front's indirect light is
// tint (diffuse W_front + k transmission W_back), each W the parallel-plane closed form, with the
// translucency factor k separate from the translucent fraction (and k = the fraction when unset).
TEST(NonDiffuseRender, LeafAddsTheBackObscuranceTimesTheTranslucencyFactor) {
  const float h_f = 0.3f, h_b = 0.5f, dmax = 1.0f, half = 100.0f;
  const Rgb above(0.5f), below(0.9f), rave(0.4f);
  Scene scene = testing::plane_above(h_f, above, half);
  Material floor;
  floor.name = "floor";
  floor.color = below;
  const uint32_t floor_material = scene.add_material(floor);
  scene.objects.push_back({"floor", make_quad({-half, -h_b, -half}, {0, 0, 2 * half}, {2 * half, 0, 0}), floor_material});
  Material leaf;
  leaf.name = "leaf";
  leaf.color = Rgb(0.6f);
  leaf.diffuse = 0.7f;
  leaf.translucent = 0.3f;
  leaf.transmission_color = Rgb(0.8f, 0.9f, 1.0f);
  const uint32_t leaf_material = scene.add_material(leaf);
  // Facing up (+y), towards the plane above.
  scene.objects.push_back({"leaf", make_quad({-half, 0, -half}, {0, 0, 2 * half}, {2 * half, 0, 0}), leaf_material});
  Camera camera;
  camera.position = {0, 0.15f, 0};
  camera.look_at = {0.1f, 0, 0};
  camera.fov_degrees = 30;
  ObscuranceSettings obs;
  obs.dmax = dmax;
  obs.rays = 16;
  obs.average_reflectivity = rave;
  obs.ambient_intensity = Rgb(1.0f);
  RenderSettings r;
  r.width = 24;
  r.height = 24;
  r.spp = 2;
  r.sampler = "random";
  const double w_front = testing::plane_obscurance("sqrt", h_f, dmax, above.r, rave.r);
  const double w_back = testing::plane_obscurance("sqrt", h_b, dmax, below.r, rave.r);
  double previous = -1;
  for (const std::optional<float> k : {std::optional<float>(), std::optional<float>(0.0f), std::optional<float>(0.5f),
                                       std::optional<float>(1.0f)}) {
    scene.materials[leaf_material].translucency = k;
    EmbreeDevice device;
    const RayScene rs(device, scene);
    const RenderResult result = render_image(rs, camera, r, obs, nullptr);
    const ImageLayer& indirect = result.image.layers[4];
    ASSERT_EQ(indirect.name, "indirect");
    for (int c = 0; c < 3; ++c) {
      const double factor = k.value_or(leaf.translucent);
      const double expected = leaf.color[c] * (leaf.diffuse * w_front + factor * leaf.transmission_color[c] * w_back);
      const auto [mean, error] = mean_and_error(indirect, c);
      EXPECT_NEAR(mean, expected, 4.5 * error) << "k " << factor << " channel " << c;
      EXPECT_LT(error, 0.003) << "too noisy to tell k = 0, 0.3, 0.5 and 1 apart";
    }
    // The factors in the loop increase after the first (unset = 0.3, then 0): the back adds more.
    const double now = mean_and_error(indirect, 2).first;
    if (k && *k > 0) EXPECT_GT(now, previous + 0.02);
    previous = now;
  }
}

TEST(NonDiffuseSettings, RoundTripAndErrors) {
  ObscuranceSettings s;
  s.nondiffuse = "ambient";
  s.translucent_occluder = 0.25f;
  s.ambient = "lightshot";
  s.lightshot_paths = 1234;
  s.expand_direct = true;
  s.vpls = 7;
  s.vpl_samples = 3;
  ObscuranceSettings back;
  read_settings(to_json(s), "/obscurance", "test.json", back);
  EXPECT_EQ(back.nondiffuse, "ambient");
  EXPECT_FLOAT_EQ(back.translucent_occluder, 0.25f);
  EXPECT_EQ(back.ambient, "lightshot");
  EXPECT_EQ(back.lightshot_paths, 1234u);
  EXPECT_TRUE(back.expand_direct);
  EXPECT_EQ(back.vpls, 7u);
  EXPECT_EQ(back.vpl_samples, 3u);
  EXPECT_NO_THROW(validate(back));
  ObscuranceSettings bad;
  bad.nondiffuse = "mirror";
  EXPECT_THROW(validate(bad), InputError);
  bad = {};
  bad.translucent_occluder = 1.5f;
  EXPECT_THROW(validate(bad), InputError);
  bad = {};
  bad.ambient = "radiosity";
  EXPECT_THROW(validate(bad), InputError);
  EXPECT_THROW(read_settings(nlohmann::json{{"nondifuse", "ambient"}}, "/obscurance", "test.json", back), InputError);
}

}  // namespace
}  // namespace obscura
