// Whole renders of the non-diffuse features: the same image on one and two threads for the demo
// scenes (mirror, glass, wax, mixed lobes, alpha-cut leaves, light shooting with VPLs), and the
// new settings read back from their JSON.
#include <gtest/gtest.h>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "core/error.h"
#include "render/render_job.h"
#include "scene/scene_loader.h"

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
    EXPECT_EQ(one.lightshot.has_value(), c.lightshot) << c.scene;
    if (c.lightshot) {
      // First hits of the first 32 paths; paths that leave through the open front make none.
      EXPECT_LE(one.lightshot->vpls.size(), 32u);
      EXPECT_GT(one.lightshot->vpls.size(), 16u);
      // The VPLs carry the first bounce, so IA keeps the later hits only.
      EXPECT_EQ(one.ambient_intensity, one.lightshot->later_ambient_intensity);
    }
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
  ObscuranceSettings back;
  read_settings(to_json(s), "/obscurance", "test.json", back);
  EXPECT_EQ(back.nondiffuse, "ambient");
  EXPECT_FLOAT_EQ(back.translucent_occluder, 0.25f);
  EXPECT_EQ(back.ambient, "lightshot");
  EXPECT_EQ(back.lightshot_paths, 1234u);
  EXPECT_TRUE(back.expand_direct);
  EXPECT_EQ(back.vpls, 7u);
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
