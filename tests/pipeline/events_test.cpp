#include "pipeline/events.h"

#include <gtest/gtest.h>

#include "synthetic.h"

namespace pointing::pipeline {
namespace {

using dataset::Phase;
using dataset::Task;

// The example scene with a plant on the floor and no camera pose.
dataset::Scene TestScene() {
  dataset::Scene s = ExampleScene();
  s.camera_pose.reset();
  dataset::SceneObject plant;
  plant.id = "plant";
  plant.center = {-1.0, 0.8, 4.0};
  plant.size = {0.4, 1.0, 0.4};
  s.objects.push_back(plant);
  return s;
}

const Eigen::Vector3d kHead(0.2, -0.4, 3.0);

// A frame whose ray goes from the head towards `aim`, resolved against the scene.
FrameState Frame(std::int64_t n, Phase phase, const Eigen::Vector3d& aim,
                 const dataset::Scene& scene, double fps = 10.0) {
  FrameState s;
  s.frame = n;
  s.time_s = n / fps;
  s.phase = phase;
  s.ray_camera = direction::Ray::Through(kHead, aim);
  s.task = direction::ResolveTask(*s.ray_camera, scene);
  return s;
}

std::vector<Event> Feed(EventGenerator& g, const std::vector<FrameState>& frames) {
  std::vector<Event> all;
  for (const auto& f : frames) {
    auto e = g.Update(f);
    all.insert(all.end(), e.begin(), e.end());
  }
  return all;
}

// Copies, so that a temporary event list may be filtered.
std::vector<Event> OfType(const std::vector<Event>& events, std::string_view type) {
  std::vector<Event> out;
  for (const auto& e : events)
    if (e.type() == type) out.push_back(e);
  return out;
}

// One gesture: `rest` non_gesture, `move` move_to, `point` point_to frames, then non_gesture.
std::vector<FrameState> Gesture(std::int64_t& n, const Eigen::Vector3d& aim,
                                const dataset::Scene& scene, int move = 3, int point = 8) {
  std::vector<FrameState> f;
  const Eigen::Vector3d rest(0.3, 0.5, 2.9);  // hand hanging: a floor point near the feet
  for (int i = 0; i < 2; ++i) f.push_back(Frame(n++, Phase::kNonGesture, rest, scene));
  for (int i = 0; i < move; ++i) f.push_back(Frame(n++, Phase::kMoveTo, aim, scene));
  for (int i = 0; i < point; ++i) f.push_back(Frame(n++, Phase::kPointTo, aim, scene));
  for (int i = 0; i < 2; ++i) f.push_back(Frame(n++, Phase::kNonGesture, rest, scene));
  return f;
}

TEST(EventGenerator, PhaseEventOnEachChangeWithGestureIds) {
  const auto scene = TestScene();
  EventGenerator g;
  std::int64_t n = 0;
  auto frames = Gesture(n, {-2.2, -0.5, 2.0}, scene);
  const auto more = Gesture(n, {-2.2, -0.5, 2.0}, scene);
  frames.insert(frames.end(), more.begin(), more.end());
  const auto phases = OfType(Feed(g, frames), "phase");
  ASSERT_EQ(phases.size(), 6u);  // move_to, point_to, non_gesture, twice
  EXPECT_EQ(std::get<PhaseEvent>(phases[0].body).phase, Phase::kMoveTo);
  EXPECT_EQ(std::get<PhaseEvent>(phases[0].body).previous, Phase::kNonGesture);
  EXPECT_EQ(std::get<PhaseEvent>(phases[1].body).phase, Phase::kPointTo);
  EXPECT_EQ(std::get<PhaseEvent>(phases[2].body).phase, Phase::kNonGesture);
  EXPECT_EQ(phases[0].gesture, 1);
  EXPECT_EQ(phases[2].gesture, 1);
  EXPECT_EQ(phases[3].gesture, 2);
  EXPECT_EQ(phases[0].frame, 2);
  EXPECT_EQ(g.counts().gestures, 2);
  EXPECT_EQ(g.counts().phase, 6);
}

TEST(EventGenerator, TargetSelectedOncePerGestureWhenStable) {
  const auto scene = TestScene();
  EventGenerator g;  // 0.2 s and 3 frames
  std::int64_t n = 0;
  const auto frames = Gesture(n, {-2.2, -0.5, 2.0}, scene);
  const auto events = Feed(g, frames);
  const auto sel = OfType(events, "target_selected");
  ASSERT_EQ(sel.size(), 1u);
  const auto& e = std::get<TargetSelectedEvent>(sel[0].body);
  EXPECT_EQ(e.target, "picture_frame");
  EXPECT_GT(e.confidence, 0.5);
  // Point_To starts at frame 5 (t = 0.5 s); 3 frames and 0.2 s later is frame 7.
  EXPECT_EQ(sel[0].frame, 7);
  EXPECT_TRUE(OfType(events, "guidance").empty());  // one decision per gesture
}

TEST(EventGenerator, NoSelectionDuringMoveToOrWhenShortOrUnstable) {
  const auto scene = TestScene();
  std::int64_t n = 0;
  {
    EventGenerator g;
    const auto frames = Gesture(n, {-2.2, -0.5, 2.0}, scene, /*move=*/12, /*point=*/2);
    EXPECT_TRUE(OfType(Feed(g, frames), "target_selected").empty());
  }
  {
    EventGenerator g;
    std::vector<FrameState> frames;
    for (int i = 0; i < 20; ++i)  // alternating targets
      frames.push_back(Frame(n++, Phase::kPointTo,
                             i % 2 ? Eigen::Vector3d(-2.2, -0.5, 2.0) : Eigen::Vector3d(-1, 0.8, 4),
                             scene));
    const auto events = Feed(g, frames);
    EXPECT_TRUE(OfType(events, "target_selected").empty());
    EXPECT_TRUE(OfType(events, "guidance").empty());
  }
}

TEST(EventGenerator, StabilityIsMeasuredInTimeAtAnyFrameRate) {
  const auto scene = TestScene();
  EventGenerator g;
  std::vector<FrameState> frames;
  for (int i = 0; i < 30; ++i)
    frames.push_back(Frame(i, Phase::kPointTo, {-2.2, -0.5, 2.0}, scene, 50.0));
  const auto sel = OfType(Feed(g, frames), "target_selected");
  ASSERT_EQ(sel.size(), 1u);
  EXPECT_EQ(sel[0].frame, 10);  // 0.2 s at 50 frames/s
}

TEST(EventGenerator, GuidanceOncePerGestureWithMeanFloorPoint) {
  const auto scene = TestScene();
  EventGenerator g;
  std::int64_t n = 0;
  const Eigen::Vector3d floor_aim(0.0, 1.3, 1.0);  // on the floor plane y = 1.3
  const auto events = Feed(g, Gesture(n, floor_aim, scene));
  const auto guid = OfType(events, "guidance");
  ASSERT_EQ(guid.size(), 1u);
  const auto& e = std::get<GuidanceEvent>(guid[0].body);
  ASSERT_TRUE(e.floor_point_camera);
  EXPECT_LT((*e.floor_point_camera - floor_aim).norm(), 1e-9);
  EXPECT_TRUE(OfType(events, "target_selected").empty());
  // Upwards, away from everything: a direction.
  EventGenerator g2;
  const auto up = OfType(Feed(g2, Gesture(n, {0.0, -3.0, 2.0}, scene)), "guidance");
  ASSERT_EQ(up.size(), 1u);
  const auto& d = std::get<GuidanceEvent>(up[0].body);
  EXPECT_FALSE(d.floor_point_camera);
  EXPECT_NEAR(d.direction_camera.norm(), 1.0, 1e-12);
  EXPECT_LT(d.direction_camera.y(), 0.0);
}

TEST(EventGenerator, NoGuidanceOntoThePersonsOwnFeet) {
  const auto scene = TestScene();
  // A hand hanging beside the body: its ray meets the floor 0.3 m from the head's foot.
  const Eigen::Vector3d feet(0.5, 1.3, 3.0);
  ASSERT_NEAR(Frame(0, Phase::kPointTo, feet, scene).task->floor_reach_m, 0.3, 1e-9);
  std::int64_t n = 0;
  EventGenerator g;
  EXPECT_TRUE(OfType(Feed(g, Gesture(n, feet, scene)), "guidance").empty());
  // The same gesture guides with the rule off, and a floor point past the bar guides with it on.
  EventGeneratorOptions off;
  off.min_guidance_reach_m = 0.0;
  EventGenerator g_off(off);
  EXPECT_EQ(OfType(Feed(g_off, Gesture(n, feet, scene)), "guidance").size(), 1u);
  const Eigen::Vector3d ahead(0.2, 1.3, 2.4);  // 0.6 m in front of the head's foot
  EventGenerator g2;
  EXPECT_EQ(OfType(Feed(g2, Gesture(n, ahead, scene)), "guidance").size(), 1u);
  // A frame aimed at the feet breaks the stable window like a frame without a ray.
  EventGenerator g3;
  std::vector<FrameState> frames;
  for (int i = 0; i < 12; ++i)
    frames.push_back(Frame(n++, Phase::kPointTo, i % 2 ? feet : ahead, scene));
  EXPECT_TRUE(OfType(Feed(g3, frames), "guidance").empty());
}

TEST(EventGenerator, CursorEveryFrameOnAScreenInMoveToAndPointTo) {
  const auto scene = TestScene();
  EventGenerator g;
  std::int64_t n = 0;
  const auto events = Feed(g, Gesture(n, {1.6, 0.0, 0.825}, scene, 3, 8));
  const auto cursors = OfType(events, "cursor");
  EXPECT_EQ(cursors.size(), 11u);
  EXPECT_TRUE(OfType(events, "target_selected").empty());
  EXPECT_TRUE(OfType(events, "guidance").empty());
  const auto& c = std::get<CursorEvent>(cursors[0].body).cursor;
  EXPECT_EQ(c.screen, "tv");
  EXPECT_NEAR(c.u, 0.5, 1e-9);
  EXPECT_NEAR(c.v, 0.5, 1e-9);
  EventGeneratorOptions o;
  o.cursor_in_move_to = false;
  EventGenerator g2(o);
  EXPECT_EQ(OfType(Feed(g2, Gesture(n, {1.6, 0.0, 0.825}, scene, 3, 8)), "cursor").size(), 8u);
}

// A cursor gesture whose ray slides off the screen onto the floor guides nowhere; a Move_To that
// only passes over the screen does not make a cursor gesture.
TEST(EventGenerator, ACursorGestureLeavingTheScreenEmitsNoGuidance) {
  const auto scene = TestScene();
  const Eigen::Vector3d tv(1.6, 0.0, 0.825), floor_aim(0.0, 1.3, 1.0);
  auto off_the_edge = [&](std::int64_t n) {
    std::vector<FrameState> f;
    for (int i = 0; i < 3; ++i) f.push_back(Frame(n++, Phase::kMoveTo, tv, scene));
    for (int i = 0; i < 5; ++i) f.push_back(Frame(n++, Phase::kPointTo, tv, scene));
    for (int i = 0; i < 8; ++i) f.push_back(Frame(n++, Phase::kPointTo, floor_aim, scene));
    f.push_back(Frame(n++, Phase::kNonGesture, floor_aim, scene));
    return f;
  };
  EventGenerator g;
  const auto events = Feed(g, off_the_edge(0));
  EXPECT_EQ(OfType(events, "cursor").size(), 8u);
  EXPECT_TRUE(OfType(events, "guidance").empty());
  EventGeneratorOptions per_frame;
  per_frame.decide_after_cursor = true;
  EventGenerator g2(per_frame);
  EXPECT_EQ(OfType(Feed(g2, off_the_edge(0)), "guidance").size(), 1u);
  // The next gesture is decided again.
  std::int64_t n = 20;
  EXPECT_EQ(OfType(Feed(g, Gesture(n, floor_aim, scene)), "guidance").size(), 1u);
  // Rising past the screen in Move_To, then pointing at the floor: guidance.
  std::vector<FrameState> past;
  for (int i = 0; i < 3; ++i) past.push_back(Frame(n++, Phase::kMoveTo, tv, scene));
  for (int i = 0; i < 8; ++i) past.push_back(Frame(n++, Phase::kPointTo, floor_aim, scene));
  EventGenerator g3;
  const auto rising = Feed(g3, past);
  EXPECT_EQ(OfType(rising, "cursor").size(), 3u);
  EXPECT_EQ(OfType(rising, "guidance").size(), 1u);
}

TEST(EventGenerator, MissingRayBreaksTheWindow) {
  const auto scene = TestScene();
  EventGenerator g;
  std::vector<FrameState> frames;
  for (int i = 0; i < 12; ++i) {
    FrameState f = Frame(i, Phase::kPointTo, {-2.2, -0.5, 2.0}, scene);
    if (i % 2) {
      f.ray_camera.reset();
      f.task.reset();
    }
    frames.push_back(f);
  }
  EXPECT_TRUE(OfType(Feed(g, frames), "target_selected").empty());
}

TEST(EventGenerator, BadInputThrows) {
  EventGeneratorOptions o;
  o.stable_frames = 0;
  EXPECT_THROW(EventGenerator{o}, std::invalid_argument);
  o = {};
  o.min_guidance_reach_m = -0.1;
  EXPECT_THROW(EventGenerator{o}, std::invalid_argument);
  EventGenerator g;
  FrameState a;
  a.time_s = 1.0;
  g.Update(a);
  a.time_s = 0.5;
  EXPECT_THROW(g.Update(a), std::invalid_argument);
}

TEST(ToJson, CarriesTypeFrameTimeAndBothFrames) {
  const auto scene = TestScene();
  EventGenerator g;
  std::int64_t n = 0;
  const auto events = Feed(g, Gesture(n, {-2.2, -0.5, 2.0}, scene));
  const auto X = direction::RobotFromCamera({1.3, 10.0});
  for (const auto& e : events) {
    const auto cam = ToJson(e);
    EXPECT_EQ(cam["type"], std::string(e.type()));
    EXPECT_EQ(cam["frame"], e.frame);
    EXPECT_DOUBLE_EQ(cam["time_s"].get<double>(), e.time_s);
    EXPECT_FALSE(cam.dump().find("robot") != std::string::npos);
  }
  const auto sel = OfType(events, "target_selected");
  ASSERT_EQ(sel.size(), 1u);
  const auto j = ToJson(sel[0], X);
  EXPECT_EQ(j["target"], "picture_frame");
  const auto& body = std::get<TargetSelectedEvent>(sel[0].body);
  const Eigen::Vector3d origin_robot = X * body.ray_camera.origin;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(j["ray"]["robot"]["origin"][i].get<double>(), origin_robot[i], 1e-12);
    EXPECT_NEAR(j["ray"]["camera"]["direction"][i].get<double>(), body.ray_camera.direction[i],
                1e-12);
  }
  // Guidance floor point in the robot frame lies on z = 0 for a floor 1.3 m below a level camera.
  EventGenerator g2;
  const auto guid = OfType(Feed(g2, Gesture(n, {0.5, 1.3, 1.5}, scene)), "guidance");
  ASSERT_EQ(guid.size(), 1u);
  const auto jg = ToJson(guid[0], direction::RobotFromCamera({1.3, 0.0}));
  EXPECT_NEAR(jg["floor_point"]["robot"][2].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(jg["floor_point"]["camera"][1].get<double>(), 1.3, 1e-9);
  // Cursor keys.
  EventGenerator g3;
  const auto cur = OfType(Feed(g3, Gesture(n, {1.6, 0.0, 0.825}, scene)), "cursor");
  ASSERT_FALSE(cur.empty());
  const auto jc = ToJson(cur[0]);
  for (const char* key : {"screen", "u", "v", "u_m", "v_m", "point"})
    EXPECT_TRUE(jc.contains(key)) << key;
}

}  // namespace
}  // namespace pointing::pipeline
