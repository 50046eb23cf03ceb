#include "sim/sepo_scenes.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "capture/calibration.h"
#include "common/check.h"
#include "dataset/io.h"
#include "sim/random.h"

namespace pointing::sim {
namespace {

constexpr int kLeft = 0, kRight = 1;
constexpr std::uint64_t kSepoKey = 0x5345504fULL;  // "SEPO"

dataset::SceneObject Box(std::string id, const Eigen::Vector3d& center,
                         const Eigen::Vector3d& size) {
  dataset::SceneObject o;
  o.id = std::move(id);
  o.center = center;
  o.size = size;
  return o;
}

// Scenario geometry (camera frame). Table: top 67 cm above the floor (SEPO III.A).
constexpr double kTableHeight = 0.67;
// Wall: the side wall at x = +1.2 m, the poster's centre 1.45 m above the floor.
constexpr double kWallX = 1.2, kPosterZ = 3.9, kPosterHeight = 1.45;
// Floor: the 3 x 3 plateau of 50 cm squares, its near edge at z = 4.8 m (the level camera sees
// the floor from 4.3 m on).
constexpr double kPlateauNearZ = 4.8;
// The moved take: the table nearer (its near edge at 1.9 m), the object 2.5 m from the camera
// (the level camera 1.3 m up sees a 67 cm table top only beyond 2.1 m).
constexpr double kNearTableZ = 2.5;

struct Place {
  Eigen::Vector2d xz;
  double yaw_deg;
};

std::vector<Place> PlacesOf(SepoScenario scenario) {
  switch (scenario) {
    case SepoScenario::kWall:  // 80 cm in front of the poster, facing it
      return {{{kWallX - 0.8, kPosterZ}, 90.0}};
    case SepoScenario::kTable:  // 0.5 m from the table's side, facing it
      return {{{-0.4 - 0.5, 2.85}, 90.0}};
    case SepoScenario::kFloor:  // three places around the plateau
      return {{{-1.5, 5.4}, 90.0}, {{1.6, 5.6}, -90.0}, {{-0.9, 4.4}, 140.0}};
    case SepoScenario::kMoved:  // at the table's near left corner, facing the box
      // (the level camera and the person then see the same face of the box)
      return {{{-0.6, kNearTableZ - 0.75}, 130.0}};
  }
  return {};
}

// Grid targets (square centres or intersections), with ids.
std::vector<std::pair<std::string, Eigen::Vector3d>> GridTargets(SepoScenario scenario,
                                                                 const Room& room) {
  std::vector<std::pair<std::string, Eigen::Vector3d>> out;
  char id[32];
  const double fy = room.floor_y();
  if (scenario == SepoScenario::kWall) {  // 14 (along z) x 10 squares of 10 cm
    const double x = kWallX - 0.02, y0 = fy - kPosterHeight - 0.5, z0 = kPosterZ - 0.7;
    for (int r = 0; r < 10; ++r) {
      for (int c = 0; c < 14; ++c) {
        std::snprintf(id, sizeof(id), "square_r%02d_c%02d", r + 1, c + 1);
        out.push_back({id, {x, y0 + 0.05 + 0.1 * r, z0 + 0.05 + 0.1 * c}});
      }
    }
  } else if (scenario == SepoScenario::kTable) {  // 5 (x) x 6 (z) squares of 10 cm
    const double y = fy - kTableHeight;
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c < 5; ++c) {
        std::snprintf(id, sizeof(id), "square_r%02d_c%02d", r + 1, c + 1);
        out.push_back({id, {-0.25 + 0.05 + 0.1 * c, y, 2.5 + 0.05 + 0.1 * r}});
      }
    }
  } else if (scenario == SepoScenario::kFloor) {  // the 4 x 4 intersections of 3 x 3 squares
    const double y = fy - 0.01;
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) {
        std::snprintf(id, sizeof(id), "cross_r%d_c%d", r + 1, c + 1);
        out.push_back({id, {-0.75 + 0.5 * c, y, kPlateauNearZ + 0.5 * r}});
      }
    }
  }
  return out;
}

double Uniform(Rng& rng, double lo, double hi) { return lo == hi ? lo : rng.Uniform(lo, hi); }

struct GestureRequest {
  std::string target_id;
  Eigen::Vector3d target;
};

// SEPO's protocol for one take: per request, point (Move_To, Point_To) and while pointing raise
// the other hand above the shoulder and lower it (Fig. 3's confirmation).
TakeScript BuildTake(const World& world, Subject subject, const Place& place,
                     const std::string& name, std::vector<GestureRequest> requests,
                     const SepoSceneOptions& options, std::uint64_t seed) {
  Rng rng(seed);
  std::shuffle(requests.begin(), requests.end(), rng.engine());
  subject.home_xz = place.xz;
  subject.home_yaw_deg = place.yaw_deg;
  TakeScript script;
  script.name = name;
  script.session = Session::kCascade;
  script.subject = subject;
  script.scene = world.scene;
  script.own_scene = true;
  for (double& p : script.sway) p = rng.Uniform(0, 2 * M_PI);
  script.body.push_back({0, 0, place.xz, place.xz, place.yaw_deg, place.yaw_deg, 0});
  for (auto& arm : script.arms) arm.push_back({0, 0, ArmMode::kRest, ArmMode::kRest, -1});
  const MotionOptions& m = options.motion;
  const int point_side = subject.handedness == dataset::Hand::kLeft ? kLeft : kRight;
  const int other_side = 1 - point_side;
  auto add_arm = [&](int side, const ArmSegment& seg) {
    auto& arm = script.arms[side];
    if (arm.back().t1 < seg.t0)
      arm.push_back({arm.back().t1, seg.t0, ArmMode::kRest, ArmMode::kRest, -1});
    arm.push_back(seg);
  };
  double t = Uniform(rng, 1.0, 2.0);
  for (const GestureRequest& request : requests) {
    GestureSpec g;
    g.id = static_cast<std::int64_t>(script.gestures.size()) + 1;
    g.task = dataset::Task::kTargetSelection;
    g.scale = rng.Bernoulli(m.large_fraction) ? dataset::Scale::kLarge : dataset::Scale::kSmall;
    g.hand = subject.handedness;
    g.target_id = request.target_id;
    g.target_start = g.target_end = request.target;
    const double move = Uniform(rng, m.min_move_s, m.max_move_s);
    const double delay = Uniform(rng, options.min_raise_delay_s, options.max_raise_delay_s);
    const double up = Uniform(rng, options.min_raise_move_s, options.max_raise_move_s);
    const double raised = Uniform(rng, options.min_raised_s, options.max_raised_s);
    const double down = Uniform(rng, options.min_raise_move_s, options.max_raise_move_s);
    // The pointing hand holds until the other hand is on its way down (SEPO: lowering it starts
    // the tracking; the pointing may end then).
    const double hold =
        std::max(Uniform(rng, m.min_hold_s, m.max_hold_s), delay + up + raised + 0.5 * down);
    const double back = Uniform(rng, m.min_return_s, m.max_return_s);
    g.move_start_s = t;
    g.hold_start_s = t + move;
    g.hold_end_s = g.hold_start_s + hold;
    g.return_end_s = g.hold_end_s + back;
    const int index = static_cast<int>(script.gestures.size());
    script.gestures.push_back(g);
    add_arm(point_side, {g.move_start_s, g.hold_start_s, ArmMode::kRest, ArmMode::kAim, index});
    add_arm(point_side, {g.hold_start_s, g.hold_end_s, ArmMode::kAim, ArmMode::kAim, index});
    add_arm(point_side, {g.hold_end_s, g.return_end_s, ArmMode::kAim, ArmMode::kRest, index});
    // The raised hand: the wave pose (hand 0.3 m above the shoulder, swaying sideways).
    const double r0 = g.hold_start_s + delay;
    add_arm(other_side, {r0, r0 + up, ArmMode::kRest, ArmMode::kWave, -1});
    add_arm(other_side, {r0 + up, r0 + up + raised, ArmMode::kWave, ArmMode::kWave, -1});
    add_arm(other_side,
            {r0 + up + raised, r0 + up + raised + down, ArmMode::kWave, ArmMode::kRest, -1});
    t = std::max(g.return_end_s, r0 + up + raised + down) + Uniform(rng, 1.0, 2.5);
  }
  for (auto& arm : script.arms)
    arm.push_back({arm.back().t1, t, ArmMode::kRest, ArmMode::kRest, -1});
  script.duration_s = t;
  script.body.push_back({t, t + 1.0, place.xz, place.xz, place.yaw_deg, place.yaw_deg, 0});
  return script;
}

// Pixels of the left image on `object` (true depth), their mean 3D point and count.
SepoObjectTruth ObjectTruth(const RenderedFrame& frame, const StereoCameraModel& camera,
                            const dataset::SceneObject& object) {
  SepoObjectTruth truth;
  truth.center_camera = object.center;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int v = 0; v < frame.depth_m.rows; ++v) {
    const float* z = frame.depth_m.ptr<float>(v);
    for (int u = 0; u < frame.depth_m.cols; ++u) {
      if (!(z[u] > 0)) continue;
      const Eigen::Vector3d p((u - camera.cx_px) * z[u] / camera.focal_px,
                              (v - camera.cy_px) * z[u] / camera.focal_px, z[u]);
      if (!OnObject(object, p, 0.002)) continue;
      sum += p;
      ++truth.visible_pixels;
    }
  }
  if (truth.visible_pixels > 0) truth.visible_center_camera = sum / truth.visible_pixels;
  return truth;
}

// Whether the moved object's paint is a colour distinct from what surrounds it (SEPO II.C
// assumes a uniformly coloured object): mean saturation of its pixels, and the share of coloured
// pixels of similar hue around it.
bool DistinctColour(const RenderedFrame& frame, const StereoCameraModel& camera,
                    const dataset::SceneObject& object) {
  cv::Mat hsv;
  cv::cvtColor(frame.left, hsv, cv::COLOR_BGR2HSV);
  cv::Mat on(frame.left.size(), CV_8U, cv::Scalar(0));
  for (int v = 0; v < on.rows; ++v) {
    for (int u = 0; u < on.cols; ++u) {
      const float z = frame.depth_m.at<float>(v, u);
      const Eigen::Vector3d p((u - camera.cx_px) * z / camera.focal_px,
                              (v - camera.cy_px) * z / camera.focal_px, z);
      if (z > 0 && OnObject(object, p, 0.002)) on.at<std::uint8_t>(v, u) = 255;
    }
  }
  if (cv::countNonZero(on) < 30) return false;
  const cv::Scalar mean = cv::mean(hsv, on);
  if (mean[1] < 90) return false;
  // Similar coloured pixels anywhere else in the view (the object is carried across it).
  int similar = 0, total = 0;
  for (int v = 0; v < on.rows; ++v) {
    for (int u = 0; u < on.cols; ++u) {
      if (on.at<std::uint8_t>(v, u)) continue;
      ++total;
      const cv::Vec3b c = hsv.at<cv::Vec3b>(v, u);
      const double dh = std::abs(c[0] - mean[0]);
      if (c[1] >= 60 && std::min(dh, 180 - dh) < 12) ++similar;
    }
  }
  return total > 0 && similar < 0.02 * total;
}

}  // namespace

std::string_view ToString(SepoScenario scenario) {
  switch (scenario) {
    case SepoScenario::kWall:
      return "wall";
    case SepoScenario::kTable:
      return "table";
    case SepoScenario::kFloor:
      return "floor";
    case SepoScenario::kMoved:
      return "moved";
  }
  return "wall";
}

std::optional<SepoScenario> ParseSepoScenario(std::string_view name) {
  for (SepoScenario s :
       {SepoScenario::kWall, SepoScenario::kTable, SepoScenario::kFloor, SepoScenario::kMoved}) {
    if (name == ToString(s)) return s;
  }
  return std::nullopt;
}

std::vector<SepoScenario> ParseSepoScenarios(std::string_view list) {
  if (list == "all")
    return {SepoScenario::kWall, SepoScenario::kTable, SepoScenario::kFloor, SepoScenario::kMoved};
  std::vector<SepoScenario> out;
  while (!list.empty()) {
    const std::size_t comma = list.find(',');
    const std::string_view name = list.substr(0, comma);
    const auto s = ParseSepoScenario(name);
    if (!s)
      throw std::invalid_argument("SEPO scenario '" + std::string(name) +
                                  "' is not wall, table, floor or moved (or all)");
    out.push_back(*s);
    list = comma == std::string_view::npos ? std::string_view() : list.substr(comma + 1);
  }
  if (out.empty()) throw std::invalid_argument("no SEPO scenario given");
  return out;
}

bool SepoSceneOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (subjects < 1) return fail("subjects must be >= 1");
  if (!(fps > 0)) return fail("fps must be > 0");
  if (table_targets < 1 || wall_targets < 1) return fail("grid targets must be >= 1");
  if (table_repetitions < 1 || wall_repetitions < 1 || floor_repetitions < 1)
    return fail("repetitions must be >= 1");
  if (object_repetitions < 0) return fail("object_repetitions must be >= 0");
  if (!(min_raise_delay_s >= 0 && min_raise_delay_s <= max_raise_delay_s) ||
      !(min_raise_move_s > 0 && min_raise_move_s <= max_raise_move_s) ||
      !(min_raised_s > 0 && min_raised_s <= max_raised_s))
    return fail("confirmation timings must be positive ranges (min <= max)");
  if (!(object_speed_mps > 0) || !(object_travel_m > 0))
    return fail("object_speed_mps and object_travel_m must be > 0");
  return true;
}

std::string SepoSizeClass(std::string_view id) {
  for (std::string_view c : {"big", "medium", "small"}) {
    if (id.size() > c.size() && id.substr(0, c.size()) == c && id[c.size()] == '_')
      return std::string(c);
  }
  return {};
}

Eigen::Vector3d SepoMotion::PositionAt(double time_s) const {
  const double s = std::clamp(time_s, start_s, end_s) - start_s;
  return start_camera + s * velocity_mps;
}

World MakeSepoWorld(SepoScenario scenario) {
  Room room;
  if (scenario == SepoScenario::kWall) room.width_m = 2 * kWallX;
  if (scenario == SepoScenario::kFloor) room.depth_m = 8.0;  // far wall at z = 7 m
  World world;
  world.room = room;
  dataset::Scene& scene = world.scene;
  scene.floor_point = Eigen::Vector3d(0, room.floor_y(), 0);
  scene.floor_normal = Eigen::Vector3d(0, -1, 0);
  scene.camera_pose = dataset::CameraPose{room.camera_height_m, 0.0};
  auto& objects = scene.objects;
  const double fy = room.floor_y();
  switch (scenario) {
    case SepoScenario::kWall: {
      const double face = kWallX;  // objects hang on the wall (their back on it)
      const double zc = 0.5 * (room.min_z() + room.max_z());
      objects.push_back(Box("wall", {face - 0.005, fy - 0.5 * room.height_m, zc},
                            {0.01, room.height_m, room.depth_m}));
      objects.push_back(
          Box("poster", {face - 0.015, fy - kPosterHeight, kPosterZ}, {0.01, 1.0, 1.4}));
      objects.push_back(Box("big_wall_clock", {face - 0.03, -0.55, 5.0}, {0.04, 0.35, 0.35}));
      objects.push_back(Box("big_calendar", {face - 0.025, 0.05, 5.05}, {0.03, 0.45, 0.32}));
      objects.push_back(Box("big_balloon", {face - 0.17, -0.35, 5.6}, {0.3, 0.35, 0.3}));
      objects.push_back(
          Box("medium_picture_frame", {face - 0.025, -0.85, 4.2}, {0.03, 0.18, 0.22}));
      objects.push_back(Box("small_pin", {face - 0.02, 0.5, 4.0}, {0.02, 0.05, 0.05}));
      objects.push_back(Box("small_note", {face - 0.02, 0.45, 5.3}, {0.02, 0.08, 0.08}));
      break;
    }
    case SepoScenario::kTable: {
      const double top = fy - kTableHeight;
      objects.push_back(Box("table", {0, fy - 0.5 * kTableHeight, 3.0}, {0.8, kTableHeight, 1.2}));
      objects.push_back(Box("big_cereal_box", {0.2, top - 0.15, 3.4}, {0.2, 0.3, 0.07}));
      objects.push_back(Box("big_juice_box", {-0.15, top - 0.125, 3.45}, {0.1, 0.25, 0.07}));
      objects.push_back(Box("medium_mug", {0.05, top - 0.05, 3.25}, {0.09, 0.1, 0.09}));
      objects.push_back(Box("medium_bowl", {0.3, top - 0.04, 3.2}, {0.16, 0.08, 0.16}));
      objects.push_back(Box("medium_book", {-0.28, top - 0.02, 3.25}, {0.15, 0.04, 0.22}));
      objects.push_back(Box("small_pen", {-0.05, top - 0.0075, 3.5}, {0.14, 0.015, 0.015}));
      objects.push_back(Box("small_apple", {0.12, top - 0.04, 3.5}, {0.08, 0.08, 0.08}));
      objects.push_back(Box("small_phone", {-0.32, top - 0.005, 3.5}, {0.07, 0.01, 0.14}));
      break;
    }
    case SepoScenario::kFloor: {
      objects.push_back(Box("plateau", {0, fy - 0.005, kPlateauNearZ + 0.75}, {1.5, 0.01, 1.5}));
      objects.push_back(Box("big_vacuum_cleaner", {-1.2, fy - 0.25, 6.2}, {0.3, 0.5, 0.3}));
      objects.push_back(Box("big_toolbox", {1.2, fy - 0.125, 6.0}, {0.45, 0.25, 0.25}));
      objects.push_back(Box("big_garbage_bin", {0.0, fy - 0.225, 6.7}, {0.35, 0.45, 0.35}));
      objects.push_back(Box("medium_shoe_box", {-1.1, fy - 0.06, 5.0}, {0.3, 0.12, 0.2}));
      objects.push_back(Box("medium_watering_can", {1.1, fy - 0.125, 5.1}, {0.2, 0.25, 0.15}));
      objects.push_back(Box("medium_flower_pot", {0.55, fy - 0.1, 6.6}, {0.2, 0.2, 0.2}));
      objects.push_back(Box("small_cup", {-0.5, fy - 0.05, 6.6}, {0.08, 0.1, 0.08}));
      objects.push_back(Box("small_ball", {1.0, fy - 0.035, 5.6}, {0.07, 0.07, 0.07}));
      break;
    }
    case SepoScenario::kMoved: {
      const double top = fy - kTableHeight;
      // A 0.6 m wide table, so the person beside it stays in the view at 2 m.
      objects.push_back(
          Box("table", {0, fy - 0.5 * kTableHeight, kNearTableZ}, {0.6, kTableHeight, 1.2}));
      // The object that will be carried away (its broad side towards the camera), and two that
      // stay.
      objects.push_back(
          Box("big_cereal_box", {0.1, top - 0.15, kNearTableZ - 0.05}, {0.22, 0.3, 0.1}));
      objects.push_back(
          Box("medium_mug", {-0.15, top - 0.05, kNearTableZ + 0.3}, {0.09, 0.1, 0.09}));
      objects.push_back(
          Box("small_apple", {0.05, top - 0.04, kNearTableZ + 0.45}, {0.08, 0.08, 0.08}));
      break;
    }
  }
  return world;
}

std::vector<SepoTake> MakeSepoTakes(SepoScenario scenario, const Subject& subject,
                                    const SepoSceneOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("SepoSceneOptions: " + why);
  const World world = MakeSepoWorld(scenario);
  const auto grid = GridTargets(scenario, world.room);
  const std::vector<Place> places = PlacesOf(scenario);
  std::vector<SepoTake> takes;
  for (std::size_t p = 0; p < places.size(); ++p) {
    const std::uint64_t seed =
        DeriveSeed(options.seed, {kSepoKey, static_cast<std::uint64_t>(subject.index),
                                  static_cast<std::uint64_t>(scenario), p});
    Rng rng(DeriveSeed(seed, {1}));
    std::vector<GestureRequest> requests;
    int targets = 0, repetitions = 0;
    switch (scenario) {
      case SepoScenario::kWall:
        targets = options.wall_targets, repetitions = options.wall_repetitions;
        break;
      case SepoScenario::kTable:
        targets = options.table_targets, repetitions = options.table_repetitions;
        break;
      case SepoScenario::kFloor:
        targets = 1, repetitions = options.floor_repetitions;
        break;
      case SepoScenario::kMoved:
        break;
    }
    // Distinct grid targets, drawn per subject and place.
    std::vector<int> order(grid.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
    std::shuffle(order.begin(), order.end(), rng.engine());
    for (int k = 0; k < targets && k < static_cast<int>(order.size()); ++k) {
      for (int r = 0; r < repetitions; ++r)
        requests.push_back({grid[order[k]].first, grid[order[k]].second});
    }
    for (const auto& o : world.scene.objects) {
      if (SepoSizeClass(o.id).empty()) continue;
      const int reps = scenario == SepoScenario::kMoved ? 0 : options.object_repetitions;
      for (int r = 0; r < reps; ++r) requests.push_back({o.id, o.center});
    }
    SepoTake take;
    take.scenario = scenario;
    std::string name = "sepo_" + std::string(ToString(scenario));
    if (places.size() > 1) name += "_" + std::to_string(p + 1);
    if (scenario == SepoScenario::kMoved) {
      const dataset::SceneObject* moved = world.scene.Find("big_cereal_box");
      requests = {{moved->id, moved->center}};
      take.script = BuildTake(world, subject, places[p], name, requests, options, seed);
      const GestureSpec& g = take.script.gestures.front();
      // Carried away (along +x, out of the view) once the confirming hand is down again.
      SepoMotion motion;
      motion.object_id = moved->id;
      motion.start_camera = moved->center;
      motion.velocity_mps = Eigen::Vector3d(options.object_speed_mps, 0, 0);
      // The protocol's end (the hand lowered, a pause): the object starts moving.
      motion.start_s = std::max(take.script.duration_s, g.return_end_s + 1.0);
      motion.end_s = motion.start_s + options.object_travel_m / options.object_speed_mps;
      take.script.duration_s = std::max(take.script.duration_s, motion.end_s + 1.0);
      take.script.body.back().t0 = take.script.duration_s;
      take.script.body.back().t1 = take.script.duration_s + 1.0;
      take.motion = motion;
    } else {
      take.script = BuildTake(world, subject, places[p], name, requests, options, seed);
    }
    takes.push_back(std::move(take));
  }
  return takes;
}

std::uint64_t ChooseSepoRenderSeed(const SepoTake& take, const SimulatedTake& simulated,
                                   const StereoCameraModel& camera, const RenderOptions& options,
                                   std::uint64_t base_seed) {
  if (!take.motion) return base_seed;
  const World world = MakeSepoWorld(take.scenario);
  const dataset::SceneObject* object = world.scene.Find(take.motion->object_id);
  POINTING_CHECK(object != nullptr, "moved object not in the scene");
  for (std::uint64_t attempt = 0; attempt < 64; ++attempt) {
    const std::uint64_t candidate = DeriveSeed(base_seed, {attempt});
    Renderer probe(world, camera, options, candidate);
    probe.SetSubject(take.script.subject);
    RenderedFrame f;
    probe.Render(simulated.poses.front(), &f);
    if (DistinctColour(f, camera, *object)) return candidate;
  }
  return base_seed;
}

void RenderSepoTake(
    const SepoTake& take, const SimulatedTake& simulated, const StereoCameraModel& camera,
    const RenderOptions& options, std::uint64_t render_seed,
    const std::function<void(std::size_t, const RenderedFrame&, const SepoObjectTruth&)>& frame) {
  World world = MakeSepoWorld(take.scenario);
  world.scene = take.script.scene;
  RenderedFrame rendered;
  if (!take.motion) {
    Renderer renderer(world, camera, options, render_seed);
    renderer.SetSubject(take.script.subject);
    for (std::size_t k = 0; k < simulated.poses.size(); ++k) {
      renderer.Render(simulated.poses[k], &rendered);
      frame(k, rendered, SepoObjectTruth{});
    }
    return;
  }
  // The moved object: a renderer per object position (the static room is cast per renderer).
  auto moved = std::find_if(world.scene.objects.begin(), world.scene.objects.end(),
                            [&](const auto& o) { return o.id == take.motion->object_id; });
  POINTING_CHECK(moved != world.scene.objects.end(), "moved object not in the scene");
  std::unique_ptr<Renderer> renderer;
  Eigen::Vector3d rendered_at = Eigen::Vector3d::Constant(1e9);
  for (std::size_t k = 0; k < simulated.poses.size(); ++k) {
    const double t = simulated.take.tracks[k].time_s;
    const Eigen::Vector3d at = take.motion->PositionAt(t);
    if (!renderer || (at - rendered_at).norm() > 1e-9) {
      moved->center = at;
      renderer = std::make_unique<Renderer>(world, camera, options, render_seed);
      renderer->SetSubject(take.script.subject);
      rendered_at = at;
    }
    renderer->Render(simulated.poses[k], &rendered);
    frame(k, rendered, ObjectTruth(rendered, camera, *moved));
  }
}

SimulationSummary WriteSepoDataset(const std::filesystem::path& root,
                                   const std::vector<SepoScenario>& scenarios,
                                   const SepoSceneOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("SepoSceneOptions: " + why);
  POINTING_CHECK(!scenarios.empty(), "WriteSepoDataset: no scenario");
  SimulatorOptions sim;
  sim.subjects = options.subjects;
  sim.seed = options.seed;
  sim.fps = options.fps;
  sim.resolution = options.resolution;
  sim.markers = false;
  sim.cascade_takes = 1;  // unused: the takes come from MakeSepoTakes
  sim.joints = true;      // SEPO's skeleton tracker gives elbows (LEH)
  sim.noise = options.noise;
  sim.tracking = options.tracking;
  const Simulator simulator(sim);
  const StereoCameraModel camera = simulator.camera();
  std::error_code ec;
  std::filesystem::create_directories(root, ec);
  if (ec || !std::filesystem::is_directory(root))
    throw FileError(root.string(), "", "cannot create the output folder: " + ec.message());
  dataset::WriteScene(root / "scene.yml", MakeSepoWorld(scenarios.front()).scene);
  SimulationSummary summary;
  summary.subjects = options.subjects;
  for (const char* p : {"non_gesture", "move_to", "point_to"}) summary.frames_per_phase[p] = 0;
  const std::string ext = options.image_format == "jpg" ? ".jpg" : ".png";
  for (const Subject& subject : simulator.subjects()) {
    for (SepoScenario scenario : scenarios) {
      for (const SepoTake& sepo : MakeSepoTakes(scenario, subject, options)) {
        SimulatedTake simulated = simulator.Simulate(sepo.script);
        dataset::Take take = simulated.take;
        take.meta->extra["session"] = "sepo";
        take.meta->extra["confirm"] = "raise-other-hand";  // the protocol the people follow
        take.meta->extra["sepo_scenario"] = std::string(ToString(scenario));
        take.dir = root / take.subject / take.name;
        std::filesystem::create_directories(take.dir);
        const bool render = options.render || sepo.motion.has_value();
        if (render) {
          RenderOptions render_options;
          render_options.image_format = options.image_format;
          for (const char* sub : {"left", "right", "masks"})
            std::filesystem::create_directories(take.dir / sub);
          std::uint64_t seed = DeriveSeed(options.seed, {kSepoKey, 0x52454e44ULL /*REND*/,
                                                         static_cast<std::uint64_t>(subject.index),
                                                         static_cast<std::uint64_t>(scenario)});
          if (sepo.motion)
            seed = ChooseSepoRenderSeed(sepo, simulated, camera, render_options, seed);
          dataset::FrameIndex index;
          std::ofstream object_csv;
          if (sepo.motion) {
            object_csv.open(take.dir / "sepo_object.csv");
            object_csv << "frame,time_s,center_x,center_y,center_z,visible_x,visible_y,visible_z,"
                          "visible_pixels\n";
          }
          RenderSepoTake(
              sepo, simulated, camera, render_options, seed,
              [&](std::size_t k, const RenderedFrame& f, const SepoObjectTruth& truth) {
                char name[32];
                std::snprintf(name, sizeof(name), "%06lld",
                              static_cast<long long>(take.tracks[k].frame));
                const std::string left = "left/" + std::string(name) + ext;
                const std::string right = "right/" + std::string(name) + ext;
                const std::string mask = "masks/" + std::string(name) + ".png";
                if (!cv::imwrite((take.dir / left).string(), f.left) ||
                    !cv::imwrite((take.dir / right).string(), f.right) ||
                    !cv::imwrite((take.dir / mask).string(), f.mask))
                  throw FileError((take.dir / left).string(), "", "cannot write the image");
                index.rows.push_back({take.tracks[k].frame, take.tracks[k].time_s, left, right});
                if (object_csv.is_open()) {
                  char row[256];
                  const Eigen::Vector3d c = truth.center_camera;
                  const Eigen::Vector3d v =
                      truth.visible_center_camera.value_or(Eigen::Vector3d::Constant(NAN));
                  std::snprintf(row, sizeof(row), "%lld,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d\n",
                                static_cast<long long>(take.tracks[k].frame), take.tracks[k].time_s,
                                c.x(), c.y(), c.z(), v.x(), v.y(), v.z(), truth.visible_pixels);
                  object_csv << row;
                }
              });
          take.frames = index;
          capture::SaveCalibration(take.dir / "calibration.yml", camera.ToCalibration());
          take.has_calibration = true;
          summary.rendered_frames += static_cast<std::int64_t>(take.tracks.size());
        }
        dataset::TrackWriteOptions with_joints;
        with_joints.shoulders = with_joints.elbows = true;
        dataset::WriteTake(take, with_joints);
        dataset::WriteTracks(take.dir / "tracks_gt.csv", simulated.truth, with_joints);
        ++summary.takes;
        summary.frames += static_cast<std::int64_t>(take.tracks.size());
        for (const auto& l : *take.labels)
          ++summary.frames_per_phase[std::string(dataset::ToString(l.phase))];
        for (const GestureSpec& g : sepo.script.gestures) {
          ++summary.gestures;
          ++summary.stage2_gestures;
          ++summary.gestures_per_scale[std::string(dataset::ToString(g.scale))];
          ++summary.gestures_per_task[std::string(dataset::ToString(g.task))];
        }
      }
    }
  }
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace pointing::sim
