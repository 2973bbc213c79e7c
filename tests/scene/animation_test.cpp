// Animation: keyframe interpolation against hand-computed values, object motion composed with the
// rest transform, scene_at_frame, the frozen bounds, and every bad animation input naming its key.
#include "scene/animation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "scene/scene_at_frame.h"
#include "scene/scene_json.h"
#include "scene/scene_loader.h"

namespace obscura {
namespace {

constexpr float kEps = 1e-5f;

void expect_near(Vec3 a, Vec3 b, float eps = kEps) {
  EXPECT_NEAR(a.x, b.x, eps);
  EXPECT_NEAR(a.y, b.y, eps);
  EXPECT_NEAR(a.z, b.z, eps);
}

Vec3 rotate(Quat q, Vec3 v) { return rotation_transform(q).vector(v); }

TEST(AnimationTrack, LinearMixesAndHoldsTheEnds) {
  KeyframeTrack<Vec3> t;
  t.times = {0, 10};
  t.values = {{0, 0, 0}, {10, 20, 0}};
  expect_near(t.at(2.5), {2.5f, 5, 0});
  expect_near(t.at(-3), {0, 0, 0});
  expect_near(t.at(12), {10, 20, 0});
}

TEST(AnimationTrack, StepHoldsEachKeyUntilTheNext) {
  KeyframeTrack<float> t;
  t.interpolation = Interpolation::kStep;
  t.times = {0, 4, 8};
  t.values = {1, 2, 3};
  EXPECT_EQ(t.at(3.9), 1);
  EXPECT_EQ(t.at(4), 2);
  EXPECT_EQ(t.at(7.99), 2);
  EXPECT_EQ(t.at(8), 3);
}

TEST(AnimationTrack, SlerpHalfwayIsHalfTheAngle) {
  KeyframeTrack<Quat> t;
  t.times = {0, 1};
  t.values = {Quat(), Quat::from_axis_angle(90, {0, 0, 1})};
  const Quat q = t.at(0.5);
  EXPECT_NEAR(q.z, std::sin(22.5 * M_PI / 180), kEps);
  EXPECT_NEAR(q.w, std::cos(22.5 * M_PI / 180), kEps);
  expect_near(rotate(t.at(0.25), {1, 0, 0}), {float(std::cos(M_PI / 8)), float(std::sin(M_PI / 8)), 0});
}

TEST(AnimationTrack, SlerpTakesTheShorterArc) {
  // -q is the same 90 degree turn; mixing towards it must still turn 45 degrees at half time,
  // not 135 the long way round.
  KeyframeTrack<Quat> t;
  t.times = {0, 1};
  t.values = {Quat(), -Quat::from_axis_angle(90, {0, 0, 1})};
  expect_near(rotate(t.at(0.5), {1, 0, 0}), {float(M_SQRT1_2), float(M_SQRT1_2), 0});
}

TEST(AnimationTrack, CubicSplineFollowsGltfHermite) {
  // glTF appendix C at s = 1/2: p = v0/2 + td/8 b0 + v1/2 - td/8 a1, with td = 2.
  KeyframeTrack<float> t;
  t.interpolation = Interpolation::kCubicSpline;
  t.times = {0, 2};
  t.values = {0, 1};
  t.in_tangents = {0, 0};
  t.out_tangents = {2, 0};
  EXPECT_NEAR(t.at(1), 0.5 + 2.0 / 8 * 2, kEps);
  t.in_tangents = {0, 4};
  EXPECT_NEAR(t.at(1), 0.5 + 2.0 / 8 * 2 - 2.0 / 8 * 4, kEps);
  // s = 1/4: h00 = 27/32, h10 = 9/64, h01 = 5/32, h11 = -3/64.
  EXPECT_NEAR(t.at(0.5), 5.0 / 32 + 2 * (9.0 / 64 * 2 - 3.0 / 64 * 4), kEps);
}

TEST(AnimationTrack, CubicSplineRotationsAreRenormalised) {
  KeyframeTrack<Quat> t;
  t.interpolation = Interpolation::kCubicSpline;
  t.times = {0, 1};
  t.values = {Quat(), Quat::from_axis_angle(120, {0, 1, 0})};
  t.in_tangents = {Quat(0, 0, 0, 0), Quat(0.3f, 0, 0, 0.2f)};
  t.out_tangents = {Quat(0, 0.5f, 0, 0), Quat(0, 0, 0, 0)};
  for (double s : {0.1, 0.5, 0.9}) EXPECT_NEAR(length(t.at(s)), 1.0f, kEps) << s;
}

Scene parse(const std::string& text) { return parse_scene_json_text(text, "test.json", ""); }

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// A box "crate" with a static transform, a second box "still", a named point light, and
// `animation` as the animation block.
std::string animated_scene(const std::string& animation, const std::string& crate_transform =
                                                             R"({"scale": 2, "translate": [5, 0, 0]})") {
  return R"({"version": 1,
    "camera": {"position": [0, 1, -10], "look_at": [0, 1, 0]},
    "objects": [
      {"name": "crate", "box": {"min": [-0.5, 0, -0.5], "max": [0.5, 1, 0.5]}, "transform": )" +
         crate_transform + R"(},
      {"name": "still", "box": {"min": [-3, 0, -3], "max": [-2, 1, -2]}}],
    "lights": [{"type": "point", "name": "bulb", "position": [0, 5, 0], "intensity": [1, 1, 1]},
               {"type": "directional", "name": "sun", "direction": [0, -1, 0], "irradiance": [2, 2, 2]},
               {"type": "area", "name": "panel", "emission": [4, 4, 4],
                "quad": {"corner": [0, 3, 0], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1]}}],
    "animation": )" + animation + "}";
}

const char* kCrateTrack = R"({"fps": 24, "frames": [0, 10], "tracks": [
    {"object": "crate", "translate": {"times": [0, 10], "values": [[0, 0, 0], [10, 0, 0]]}}]})";

TEST(AnimationJson, TrackReplacesTheStaticTranslationAndKeepsItsScale) {
  const Scene s = parse(animated_scene(kCrateTrack));
  ASSERT_TRUE(s.animation);
  EXPECT_EQ(s.animation->fps, 24);
  EXPECT_EQ(s.animation->first_frame, 0);
  EXPECT_EQ(s.animation->last_frame, 10);
  EXPECT_TRUE(s.animation->moves(0));
  EXPECT_FALSE(s.animation->moves(1));
  // Rest: scale 2 then translate (5, 0, 0): x in [4, 6], y in [0, 2].
  expect_near(s.objects[0].mesh.bounds().lo, {4, 0, -1});
  // At frame 10 the track's translation (10, 0, 0) replaces the static one; the scale stays.
  const Scene f = scene_at_frame(s, 10);
  expect_near(f.objects[0].mesh.bounds().lo, {9, 0, -1}, 1e-4f);
  expect_near(f.objects[0].mesh.bounds().hi, {11, 2, 1}, 1e-4f);
  // At frame 5 the track says (5, 0, 0): the rest pose; at 2.5 halfway to the origin.
  expect_near(s.animation->object_motion(0, 5).point({1, 2, 3}), {1, 2, 3}, 1e-5f);
  expect_near(s.animation->object_motion(0, 2.5).point({4, 0, 0}), {1.5f, 0, 0}, 1e-5f);
  // Only what has tracks moves.
  EXPECT_EQ(f.objects[1].mesh.positions, s.objects[1].mesh.positions);
  EXPECT_EQ(f.objects[2].mesh.positions, s.objects[2].mesh.positions);
}

TEST(AnimationJson, RotationAndScaleTracksComposeAsScaleRotateTranslate) {
  const Scene s = parse(animated_scene(R"({"frames": [0, 4], "tracks": [{"object": "crate",
      "rotate": {"times": [0, 4], "values": [{"angle": 0, "axis": [0, 1, 0]}, [0, 0.7071068, 0, 0.7071068]]},
      "scale": {"times": [0], "values": [[1, 3, 1]]}}]})"));
  EXPECT_EQ(s.animation->fps, 24);  // the default
  // Frame 4: scale (1, 3, 1), turn 90 degrees about y, then the rest translation (5, 0, 0):
  // the box corner (0.5, 1, 0.5) goes to (0.5, 3, 0.5) -> (0.5, 3, -0.5) -> (5.5, 3, -0.5).
  const Scene f = scene_at_frame(s, 4);
  const Transform rest = Transform::translate({5, 0, 0}) * Transform::scale({2, 2, 2});
  expect_near(s.animation->object_motion(0, 4).point(rest.point({0.5f, 1, 0.5f})), {5.5f, 3, -0.5f}, 1e-5f);
  expect_near(f.objects[0].mesh.bounds().lo, {4.5f, 0, -0.5f}, 1e-5f);
  expect_near(f.objects[0].mesh.bounds().hi, {5.5f, 3, 0.5f}, 1e-5f);
}

TEST(SceneAtFrame, CameraAndLightsFollowTheirTracks) {
  const Scene s = parse(animated_scene(R"({"frames": [0, 10], "tracks": [
      {"camera": {"position": {"times": [0, 10], "values": [[0, 1, -10], [0, 1, -20]]},
                  "fov": {"times": [0, 10], "values": [40, 60], "interpolation": "step"}}},
      {"light": "bulb", "intensity": {"times": [0, 10], "values": [[0, 0, 0], [2, 4, 6]]}},
      {"light": "sun", "direction": {"times": [0, 10], "values": [[0, -1, 0], [1, 0, 0]]}},
      {"light": "panel", "emission": {"times": [0, 10], "values": [[4, 4, 4], [0, 0, 0]]},
                         "translate": {"times": [0, 10], "values": [[0, 0, 0], [0, -1, 0]]}}]})"));
  const Scene f = scene_at_frame(s, 5);
  expect_near(f.camera->position, {0, 1, -15});
  EXPECT_EQ(f.camera->fov_degrees, 40);
  EXPECT_EQ(scene_at_frame(s, 10).camera->fov_degrees, 60);
  EXPECT_EQ(f.point_lights[0].intensity, Rgb(1, 2, 3));
  expect_near(f.directional_lights[0].direction, normalize(Vec3(0.5f, -0.5f, 0)));
  EXPECT_EQ(f.materials[f.objects[2].material].emission, Rgb(2, 2, 2));
  EXPECT_EQ(s.materials[s.objects[2].material].emission, Rgb(4, 4, 4));  // the rest scene is untouched
  EXPECT_NEAR(f.objects[2].mesh.bounds().lo.y, 2.5f, 1e-6f);
  EXPECT_FALSE(s.animation->moves(0));
  EXPECT_TRUE(s.animation->moves(2));
}

TEST(SceneAtFrame, FrameOutsideTheRangeOrStaticSceneIsAnError) {
  Scene s = parse(animated_scene(kCrateTrack));
  for (double bad : {-1.0, 11.0}) {
    try {
      scene_at_frame(s, bad);
      FAIL() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("outside the animation's frames 0 to 10"), std::string::npos) << e.what();
    }
  }
  s.animation.reset();
  try {
    scene_at_frame(s, 0);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no animation"), std::string::npos) << e.what();
  }
}

TEST(SceneAtFrame, AnimationBoundsCoverEveryFrameAndAreShared) {
  const Scene s = load_scene("builtin:cornell-box");  // static: shared bounds are the bounds
  EXPECT_FALSE(s.animation_bounds);
  const Scene a = parse(animated_scene(kCrateTrack));
  const Bounds3 b = animation_world_bounds(a);
  expect_near(b.hi, {11, 3, 1}, 1e-4f);    // the crate at frame 10 (x up to 11), the panel at y = 3
  expect_near(b.lo, {-3, 0, -3}, 1e-4f);  // "still", and the crate at frame 0 (x from -1)
  Scene with = a;
  with.animation_bounds = b;
  const Scene f0 = scene_at_frame(with, 0), f10 = scene_at_frame(with, 10);
  EXPECT_EQ(f0.shared_bounds().hi, f10.shared_bounds().hi);
  EXPECT_EQ(f0.shared_bounds().lo, f10.shared_bounds().lo);
  EXPECT_NE(f0.bounds().hi, f10.bounds().hi);
}

struct BadAnimation {
  const char* animation;
  const char* key;
  const char* message;
};

TEST(AnimationJson, BadInputNamesTheKey) {
  const BadAnimation cases[] = {
      {R"({"frames": [0, 10], "tracks": [{"object": "crat", "translate": {"times": [0], "values": [[0,0,0]]}}]})",
       "key /animation/tracks/0/object", "unknown object 'crat' (did you mean 'crate'?)"},
      {R"({"frames": [0, 10], "tracks": [{"object": "crate", "translate": {"times": [0, 5, 5], "values": [[0,0,0],[1,0,0],[2,0,0]]}}]})",
       "key /animation/tracks/0/translate/times/2", "strictly increasing (5 follows 5)"},
      {R"({"frames": [0, 10], "tracks": [{"object": "crate", "translate": {"times": [0, 5], "values": [[0,0,0]]}}]})",
       "key /animation/tracks/0/translate/values", "1 values for 2 times"},
      {R"({"frames": [0, 10], "tracks": []})", "key /animation/tracks", "empty list of tracks"},
      {R"({"frames": [0, 10], "tracks": [{"object": "crate"}]})", "key /animation/tracks/0", "empty track"},
      {R"({"frames": [0, 10], "tracks": [{"object": "crate", "translate": {"times": [], "values": []}}]})",
       "key /animation/tracks/0/translate/times", "empty track"},
      {R"({"frames": [0, 10], "tracks": [{"object": "crate", "translate": {"times": [0], "values": [[0,0]]}}]})",
       "key /animation/tracks/0/translate/values/0", "expected an array of 3 numbers, got 2 elements"},
      {R"({"frames": [0, 10], "tracks": [{"object": "crate", "translate": {"times": [0], "values": [[0,0,0]], "interpolation": "cubic"}}]})",
       "key /animation/tracks/0/translate/interpolation", "unknown interpolation 'cubic'"},
      {R"({"frames": [0, 10], "tracks": [{"object": "crate", "rotate": {"times": [0], "values": [[0,0,0,0]]}}]})",
       "key /animation/tracks/0/rotate/values/0", "zero quaternion"},
      {R"({"frames": [5, 5], "tracks": [{"object": "crate", "translate": {"times": [0], "values": [[0,0,0]]}}]})",
       "key /animation/frames", "empty frame range: last (5) must exceed first (5)"},
      {R"({"frames": [0, 10], "fps": 0})", "key /animation/fps", "must be > 0"},
      {R"({"frames": [0, 10], "fsp": 24})", "key /animation/fsp", "did you mean 'fps'"},
      {R"({"fps": 24})", "key /animation/frames", "missing required key 'frames'"},
      {R"({"frames": [0, 10], "tracks": [{"light": "bulbs", "intensity": {"times": [0], "values": [[1,1,1]]}}]})",
       "key /animation/tracks/0/light", "unknown light 'bulbs' (did you mean 'bulb'?)"},
      {R"({"frames": [0, 10], "tracks": [{"light": "bulb", "direction": {"times": [0], "values": [[1,1,1]]}}]})",
       "key /animation/tracks/0/direction", "unknown key 'direction'"},
      {R"({"frames": [0, 10], "tracks": [{"light": "bulb", "intensity": {"times": [0], "values": [[-1,1,1]]}}]})",
       "key /animation/tracks/0/intensity/values/0/0", "colour components must be >= 0"},
      {R"({"frames": [0, 10], "tracks": [{"object": "crate", "translate": {"times": [0], "values": [[0,0,0]], "in_tangents": [[0,0,0]]}}]})",
       "key /animation/tracks/0/translate/in_tangents", "cubicspline' only"},
      {R"({"frames": [0, 10], "tracks": [{"object": "crate", "translate": {"times": [0], "values": [[0,0,0]], "interpolation": "cubicspline"}}]})",
       "key /animation/tracks/0/translate/in_tangents", "missing required key"},
      {R"({"frames": [0, 10], "tracks": [{"object": "crate", "scale": {"times": [0], "values": [0]}}]})",
       "key /animation/tracks/0/scale/values/0", "scale must not be zero"},
      {R"({"frames": [0, 10], "tracks": [{"camera": {"fov": {"times": [0], "values": [180]}}}]})",
       "key /animation/tracks/0/camera/fov/values/0", "outside (0, 180)"},
      {R"({"frames": [0, 10], "tracks": [{"camera": {}}]})", "key /animation/tracks/0/camera", "empty track"},
      {R"({"frames": [0, 10], "tracks": [{"camera": {"fov": {"times": [0], "values": [40]}}}, {"camera": {"fov": {"times": [0], "values": [40]}}}]})",
       "key /animation/tracks/1", "a second track for the camera (the first is /animation/tracks/0)"},
      {R"({"frames": [0, 10], "tracks": [{"object": "crate", "light": "bulb"}]})", "key /animation/tracks/0",
       "both 'object' and 'light'"},
  };
  for (const BadAnimation& c : cases) {
    const std::string e = error_of(animated_scene(c.animation));
    EXPECT_NE(e.find(std::string("test.json: ") + c.key + ":"), std::string::npos) << c.animation << "\n" << e;
    EXPECT_NE(e.find(c.message), std::string::npos) << c.animation << "\n" << e;
  }
}

TEST(AnimationJson, AnimatedObjectNeedsATransformOfChannels) {
  const std::string e = error_of(animated_scene(kCrateTrack, R"({"matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0]})"));
  EXPECT_NE(e.find("key /objects/0/transform:"), std::string::npos) << e;
  EXPECT_NE(e.find("cannot be a matrix"), std::string::npos) << e;
  const std::string list = error_of(animated_scene(kCrateTrack, R"([{"scale": 2}, {"translate": [1, 0, 0]}])"));
  EXPECT_NE(list.find("key /objects/0/transform:"), std::string::npos) << list;
  // A list of one step is one step.
  EXPECT_EQ(error_of(animated_scene(kCrateTrack, R"([{"scale": 2}])")), "(no error)");
}

TEST(AnimationJson, DuplicateObjectNamesAreAmbiguousForTracks) {
  const std::string text = R"({"version": 1, "objects": [
      {"name": "twin", "box": {"min": [0,0,0], "max": [1,1,1]}},
      {"name": "twin", "box": {"min": [2,0,0], "max": [3,1,1]}}],
    "animation": {"frames": [0, 1], "tracks": [{"object": "twin", "translate": {"times": [0], "values": [[0,0,0]]}}]}})";
  const std::string e = error_of(text);
  EXPECT_NE(e.find("key /animation/tracks/0/object:"), std::string::npos) << e;
  EXPECT_NE(e.find("used by /objects/0 and /objects/1"), std::string::npos) << e;
}

// builtin:cornell-moving: the ball stays on the floor, clear of the blocks' boxes, and rolls
// without slipping (its contact point does not move) at every frame.
TEST(AnimationBuiltin, CornellBallRollsWithoutSlippingClearOfTheBlocks) {
  const Scene s = load_scene("builtin:cornell-moving");
  ASSERT_TRUE(s.animation && s.animation_bounds);
  EXPECT_EQ(s.animation->first_frame, 0);
  EXPECT_EQ(s.animation->last_frame, 72);
  size_t ball = s.objects.size(), short_block = ball, tall_block = ball;
  for (size_t i = 0; i < s.objects.size(); ++i) {
    if (s.objects[i].name == "ball") ball = i;
    if (s.objects[i].name == "short_block") short_block = i;
    if (s.objects[i].name == "tall_block") tall_block = i;
    EXPECT_EQ(s.animation->moves(i), s.objects[i].name == "ball") << s.objects[i].name;
  }
  ASSERT_LT(ball, s.objects.size());
  const Animation& a = *s.animation;
  const Vec3 rest_centre = s.objects[ball].mesh.bounds().center();
  const float radius = s.objects[ball].mesh.bounds().diagonal().y / 2;
  const double speed = length(a.object_motion(ball, 72).point(rest_centre) - rest_centre) / 72;  // per frame
  EXPECT_GT(speed, 0.005);
  for (int f = 0; f <= 72; ++f) {
    const Transform motion = a.object_motion(ball, f);
    const Vec3 centre = motion.point(rest_centre);
    EXPECT_NEAR(centre.y, radius, 1e-5f) << f;
    const Bounds3 b = scene_at_frame(s, f).objects[ball].mesh.bounds();
    for (size_t block : {short_block, tall_block}) {
      const Bounds3 o = s.objects[block].mesh.bounds();
      const bool apart = b.hi.x < o.lo.x || b.lo.x > o.hi.x || b.hi.z < o.lo.z || b.lo.z > o.hi.z;
      EXPECT_TRUE(apart) << "frame " << f << " meets " << s.objects[block].name;
    }
    // The material point touching the floor at frame f, a moment before and after.
    const Vec3 contact_rest = motion.inverse().point(centre - Vec3(0, radius, 0));
    const double h = 0.01;
    const Vec3 v = (a.object_motion(ball, f + h).point(contact_rest) - a.object_motion(ball, f - h).point(contact_rest)) /
                   float(2 * h);
    if (f > 0 && f < 72) EXPECT_LT(length(v), 0.01 * speed) << "frame " << f;  // rolling, not sliding
  }
}

TEST(AnimationJson, StaticSceneHasNoAnimation) {
  const Scene s = parse(R"({"version": 1, "objects": [{"box": {"min": [0,0,0], "max": [1,1,1]}}]})");
  EXPECT_FALSE(s.animation);
  EXPECT_FALSE(s.animation_bounds);
}

}  // namespace
}  // namespace obscura
