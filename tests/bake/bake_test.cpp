// Bakes against closed forms (a floor under a parallel plane, the inside of a sphere), and the
// properties a production baker needs: the same result on any thread count, a resumed bake equal
// to an uninterrupted one, patches that follow their triangles, clean handling of bad meshes.
// Closed-form tolerances: where every element has the same expected W (the floor), the elements
// are independent replicas and their spread is the real error whatever the sampler
// (support/replicas.h); the random sampler's own standard error elsewhere.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "accel/embree_device.h"
#include "accel/ray_scene.h"
#include "bake/bake_checkpoint.h"
#include "bake/bake_elements.h"
#include "bake/bake_job.h"
#include "bake/bake_preview.h"
#include "bake/baker.h"
#include "core/error.h"
#include "scene/builtin_scenes.h"
#include "support/analytic_scenes.h"
#include "support/bake_run.h"
#include "support/closed_forms.h"
#include "support/replicas.h"

namespace obscura {
namespace {

using testing::bake;
using testing::Baked;

Scene floor_under_plane(float h, Rgb plane_r) {
  Scene s = testing::plane_above(h, plane_r);
  Material floor;
  floor.name = "floor";
  s.objects.push_back({"floor", testing::floor_grid(9, 0.4f), s.add_material(floor)});
  return s;
}

constexpr double kSigmas = 4.5;

// Every floor element's W against the closed form. The elements have the same expected W and
// are independently randomised, so their spread gives the tolerance (the sample-variance
// standard error overstates the structured samplers' error about 100x).
void expect_plane_closed_form(const std::string& target, const std::string& sampler) {
  const float h = 0.5f, dmax = 1.25f;
  const Rgb plane_r(0.8f, 0.4f, 0.2f), rave(0.3f, 0.5f, 0.7f);
  const Scene scene = floor_under_plane(h, plane_r);
  BakeSettings settings;
  settings.target = parse_bake_target(target, "test");
  settings.rays = 2048;
  settings.patch_size = 0.2f;
  settings.objects = {"floor"};  // the plane above only occludes
  ObscuranceSettings obscurance;
  obscurance.dmax = dmax;
  obscurance.average_reflectivity = rave;
  RenderSettings render;
  render.sampler = sampler;
  const Baked b = bake(scene, settings, obscurance, render);
  const size_t n = b.elements.elements.size();
  ASSERT_GT(n, 40u);
  for (size_t i = 0; i < n; ++i) ASSERT_EQ(b.elements.elements[i].object, 1u) << "only the floor is baked";
  for (int ch = 0; ch < 3; ++ch) {
    const double exact = testing::plane_obscurance("sqrt", h, dmax, plane_r[ch], rave[ch]);
    // The ray origins sit up to 1.5e-5 above the floor (accel offset_scale): the plane that much nearer.
    const double allowance =
        std::fabs(testing::plane_obscurance("sqrt", h - 1.5e-5, dmax, plane_r[ch], rave[ch]) - exact) + 1e-6;
    std::vector<double> w(n);
    for (size_t i = 0; i < n; ++i) w[i] = b.values.obscurance[i][ch];
    EXPECT_TRUE(testing::mean_matches(w, exact, allowance)) << target << " channel " << ch;
    EXPECT_TRUE(testing::each_matches(w, exact, allowance)) << target << " channel " << ch;
    const double power = sampler == "random" ? 0.01 : 0.002;  // a bias of 2 % (random) or 0.4 % fails
    EXPECT_LT(testing::mean_tolerance(w, allowance), power * exact) << "the test must be able to fail";
  }
}

TEST(VertexBake, FloorUnderPlaneMatchesClosedForm) { expect_plane_closed_form("vertex", "halton"); }
TEST(VertexBake, FloorUnderPlaneMatchesClosedFormRandom) { expect_plane_closed_form("vertex", "random"); }
TEST(PatchBake, FloorUnderPlaneMatchesClosedForm) { expect_plane_closed_form("patch", "halton"); }
TEST(PatchBake, FloorUnderPlaneMatchesClosedFormStratified) { expect_plane_closed_form("patch", "stratified"); }

// The inside of a sphere: every vertex's W against eq. sphere_obscurance. 192 x 96 segments put
// the facets at most R (1 - cos(pi / 96)) = 5.4e-4 R inside the sphere, which moves b by that
// relative amount and W (|dW/db| <= 2b R_s) by < 4e-4: the tessellation allowance. Many
// elements are compared, so each at 5.5 standard errors (false alarms < 1e-3 over all of them),
// and their mean at 4.5 of the mean's.
TEST(VertexBake, InsideSphereMatchesClosedForm) {
  const float radius = 1.0f, dmax = 1.2f;
  const Rgb sphere_r(0.6f, 0.3f, 0.9f), rave(0.5f);
  const Scene scene = testing::sphere_inside(radius, sphere_r, 192);
  BakeSettings settings;
  settings.rays = 512;
  ObscuranceSettings obscurance;
  obscurance.dmax = dmax;
  obscurance.average_reflectivity = rave;
  RenderSettings render;
  render.sampler = "random";  // its sample variance is an unbiased error estimate
  const Baked b = bake(scene, settings, obscurance, render);
  const double tessellation = 4e-4;
  ASSERT_GT(b.values.size(), 10000u);
  for (int ch = 0; ch < 3; ++ch) {
    const double exact = testing::sphere_obscurance("sqrt", radius, dmax, sphere_r[ch], rave[ch]);
    double sum = 0, var = 0;
    size_t outliers = 0;
    for (size_t i = 0; i < b.values.size(); ++i) {
      const double w = b.values.obscurance[i][ch], se = b.values.std_error[i][ch];
      sum += w;
      var += se * se;
      if (std::fabs(w - exact) > 5.5 * se + tessellation) ++outliers;
    }
    const double n = static_cast<double>(b.values.size());
    EXPECT_EQ(outliers, 0u) << "channel " << ch;
    EXPECT_NEAR(sum / n, exact, kSigmas * std::sqrt(var) / n + tessellation) << "channel " << ch;
  }
}

// Adaptive: every element stops below the target or at the cap, stays on the closed form, and
// the open floor needs fewer rays than the cap.
TEST(VertexBake, AdaptiveStopsAtTheTargetAndMatchesClosedForm) {
  const float h = 0.5f, dmax = 1.25f;
  const Rgb plane_r(0.8f, 0.4f, 0.2f), rave(0.3f, 0.5f, 0.7f);
  const Scene scene = floor_under_plane(h, plane_r);
  BakeSettings settings;
  settings.rays = 32;
  settings.target_error = 0.01f;
  settings.max_rays = 4096;
  settings.objects = {"floor"};
  ObscuranceSettings obscurance;
  obscurance.dmax = dmax;
  obscurance.average_reflectivity = rave;
  RenderSettings render;
  render.sampler = "random";
  const Baked b = bake(scene, settings, obscurance, render);
  uint64_t total = 0;
  for (size_t i = 0; i < b.values.size(); ++i) {
    const uint32_t rays = b.values.rays[i];
    total += rays;
    ASSERT_EQ(rays % 32, 0u);
    for (int ch = 0; ch < 3; ++ch) {
      if (rays < settings.max_rays) ASSERT_LT(b.values.std_error[i][ch], 0.01f) << "element " << i;
      const double exact = testing::plane_obscurance("sqrt", h, dmax, plane_r[ch], rave[ch]);
      EXPECT_NEAR(b.values.obscurance[i][ch], exact, kSigmas * b.values.std_error[i][ch] + 1e-6) << "element " << i;
    }
  }
  EXPECT_LT(total, uint64_t(settings.max_rays) * b.values.size() / 2);
}

TEST(Bake, SameResultOnOneAndTwoThreads) {
  const Scene scene = *make_builtin_scene("cornell-box");
  for (const char* target : {"vertex", "patch"}) {
    BakeSettings settings;
    settings.target = parse_bake_target(target, "test");
    settings.rays = 16;
    settings.patch_size = 0.05f;
    settings.ao = true;
    ObscuranceSettings obscurance;
    RenderSettings one, two;
    one.threads = 1;
    two.threads = 2;
    BakeJobOptions small_chunks;
    small_chunks.chunk_size = 7;  // many chunks, so the two threads interleave
    const Baked a = bake(scene, settings, obscurance, one, small_chunks);
    const Baked b = bake(scene, settings, obscurance, two, small_chunks);
    ASSERT_EQ(a.values.size(), b.values.size());
    for (size_t i = 0; i < a.values.size(); ++i) {
      ASSERT_EQ(a.values.obscurance[i], b.values.obscurance[i]) << target << " element " << i;
      ASSERT_EQ(a.values.ao[i], b.values.ao[i]) << target << " element " << i;
    }
  }
}

TEST(Bake, ResumeAfterInterruptionEqualsUninterrupted) {
  const Scene scene = *make_builtin_scene("cornell-box");
  BakeSettings settings;
  settings.target = BakeTarget::Patch;
  settings.rays = 8;
  settings.patch_size = 0.007f;  // ~160k patches: many waves of chunks
  settings.ao = true;
  ObscuranceSettings obscurance;
  RenderSettings render;
  const Baked whole = bake(scene, settings, obscurance, render);
  ASSERT_GT(whole.values.size(), 100000u);

  const std::string path =
      (std::filesystem::temp_directory_path() / ("obscura_resume_test_" + std::to_string(::getpid()) + ".ckpt")).string();
  std::filesystem::remove(path);
  BakeJobOptions job;
  job.checkpoint = path;
  job.checkpoint_interval = 0;
  job.chunk_size = 64;
  job.fingerprint.parts = {{"test", 1234}};
  Progress progress;
  std::thread interrupter([&] {
    while (progress.done < whole.values.size() / 3) std::this_thread::sleep_for(std::chrono::microseconds(200));
    progress.cancel = true;
  });
  EXPECT_THROW(bake(scene, settings, obscurance, render, job, &progress), Cancelled);
  interrupter.join();
  ASSERT_TRUE(std::filesystem::exists(path));

  job.resume = true;
  Progress again;
  const Baked resumed = bake(scene, settings, obscurance, render, job, &again);
  EXPECT_GT(resumed.stats.resumed_elements, 0u);
  EXPECT_LT(resumed.stats.resumed_elements, whole.values.size());
  ASSERT_EQ(resumed.values.size(), whole.values.size());
  for (size_t i = 0; i < whole.values.size(); ++i) {
    ASSERT_EQ(resumed.values.obscurance[i], whole.values.obscurance[i]) << "element " << i;
    ASSERT_EQ(resumed.values.ao[i], whole.values.ao[i]) << "element " << i;
    ASSERT_EQ(resumed.values.rays[i], whole.values.rays[i]) << "element " << i;
  }

  // A checkpoint of other settings is refused, not silently mixed in.
  job.fingerprint.parts = {{"test", 999}};
  EXPECT_THROW(bake(scene, settings, obscurance, render, job), InputError);
  // No checkpoint yet: the same options start from scratch (the first run of a restartable job).
  std::filesystem::remove(path);
  const Baked fresh = bake(scene, settings, obscurance, render, job);
  EXPECT_FALSE(fresh.stats.resumed);
  EXPECT_EQ(fresh.stats.resumed_elements, 0u);
  std::filesystem::remove(path);
}

// Saves go by time, not by waves of chunks: a bake of 64 slow vertices (fewer than one wave of
// the old 64 x 256 elements) checkpoints while it runs, and what it saved is what it baked.
TEST(Bake, SmallSlowBakeCheckpointsByTime) {
  const Scene scene = *make_builtin_scene("cornell-box");
  BakeSettings settings;
  settings.rays = 65536;  // 16384 ran in 0.1 s on a quiet core, under the four intervals asked below
  ObscuranceSettings obscurance;
  RenderSettings render;
  render.threads = 1;
  const std::string path =
      (std::filesystem::temp_directory_path() / ("obscura_timed_" + std::to_string(::getpid()) + ".ckpt")).string();
  std::filesystem::remove(path);
  BakeJobOptions job;
  job.checkpoint = path;
  job.checkpoint_interval = 0.05;
  job.fingerprint.parts = {{"test", 1}};
  const Baked b = bake(scene, settings, obscurance, render, job);
  ASSERT_LT(b.values.size(), 1000u);
  std::printf("%zu elements in %.2f s: %u checkpoints\n", b.values.size(), b.stats.seconds, b.stats.checkpoints_saved);
  ASSERT_GT(b.stats.seconds, 4 * job.checkpoint_interval) << "the bake must outlast several intervals";
  EXPECT_GE(b.stats.checkpoints_saved, 2u);
  ASSERT_TRUE(std::filesystem::exists(path));

  BakeCheckpoint saved;
  saved.fingerprint = job.fingerprint.digest();
  saved.chunk_size = chunk_size_for(b.values.size());
  saved.done.assign((b.values.size() + saved.chunk_size - 1) / saved.chunk_size, 0);
  BakeValues values;
  values.resize(b.values.size(), false);
  load_checkpoint(path, saved, values);
  size_t done = 0;
  for (size_t c = 0; c < saved.done.size(); ++c) {
    if (!saved.done[c]) continue;
    ++done;
    for (size_t i = c * saved.chunk_size; i < std::min(values.size(), (c + 1) * saved.chunk_size); ++i)
      ASSERT_EQ(values.obscurance[i], b.values.obscurance[i]) << "element " << i;
  }
  EXPECT_GT(done, 0u);
  std::filesystem::remove(path);
}

TEST(PatchBake, PatchesTileTheirTrianglesAndBudgetFollowsArea) {
  const Scene scene = *make_builtin_scene("cornell-box");
  BakeSettings settings;
  settings.target = BakeTarget::Patch;
  settings.patch_size = 0.03f;
  Warnings warnings;
  const BakeElements e = make_bake_elements(scene, settings, warnings);
  double patch_area = 0;
  for (const BakeElement& p : e.elements) patch_area += p.area;
  EXPECT_NEAR(patch_area, [&] {
    double a = 0;
    for (const SceneObject& o : scene.objects) a += o.mesh.area();
    return a;
  }(), 1e-4);
  // Every patch's edges are at most patch_size long, and the lookup finds each patch from its centre.
  for (size_t i = 0; i < e.elements.size(); ++i) {
    const BakeElement& p = e.elements[i];
    const TriangleMesh& mesh = scene.objects[p.object].mesh;
    const auto at = [&](Vec2 b) {
      return mesh.positions[mesh.indices[3 * p.triangle]] * (1 - b.x - b.y) +
             mesh.positions[mesh.indices[3 * p.triangle + 1]] * b.x + mesh.positions[mesh.indices[3 * p.triangle + 2]] * b.y;
    };
    for (int k = 0; k < 3; ++k) ASSERT_LE(length(at(p.corner[k]) - at(p.corner[(k + 1) % 3])), 0.03f * 1.0001f);
    BakeValues marker;
    marker.resize(e.elements.size(), false);
    marker.obscurance[i] = Rgb(1.0f);
    const Vec2 c = (p.corner[0] + p.corner[1] + p.corner[2]) * (1.0f / 3.0f);
    ASSERT_EQ(baked_value_at(e, marker, scene, p.object, p.triangle, c.x, c.y), Rgb(1.0f)) << "patch " << i;
    if (i > 2000) break;  // the lookup check is O(n) per patch; a sample suffices
  }
  const std::vector<uint32_t> budget = patch_ray_budget(e, 10);
  uint64_t total = 0;
  for (uint32_t r : budget) total += r;
  EXPECT_NEAR(double(total), 10.0 * e.elements.size(), 1.0 + e.elements.size() * 0.01);
}

TEST(VertexBake, BadMeshesBakeWithWarningsAndFiniteValues) {
  Scene scene = testing::plane_above(0.3f, Rgb(0.5f), 2.0f);
  TriangleMesh bad = testing::floor_grid(5, 1.0f);
  bad.positions.push_back({NAN, 0, 0});         // a NaN vertex ...
  bad.indices.insert(bad.indices.end(), {0, 1, static_cast<uint32_t>(bad.positions.size() - 1)});
  bad.indices.insert(bad.indices.end(), {2, 2, 3});  // ... and a degenerate triangle
  Material m;
  const uint32_t mat = scene.add_material(m);
  clean_mesh(bad, "test mesh", scene.warnings);
  scene.objects.push_back({"bad", bad, mat});
  EXPECT_FALSE(scene.warnings.empty());
  BakeSettings settings;
  settings.rays = 32;
  settings.ao = true;
  const Baked b = bake(scene, settings, ObscuranceSettings{});
  size_t unusable = 0;
  for (size_t i = 0; i < b.values.size(); ++i) {
    ASSERT_TRUE(b.values.obscurance[i].is_finite()) << i;
    ASSERT_TRUE(std::isfinite(b.values.ao[i])) << i;
    unusable += b.elements.elements[i].usable ? 0 : 1;
  }
  EXPECT_EQ(unusable, 1u);  // the NaN vertex: no triangle uses it any more
}

}  // namespace
}  // namespace obscura
