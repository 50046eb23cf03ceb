// Runtime faults (issue 9): pointing-robot, as a user runs it, over rendered takes of the
// simulator's fault scenarios (docs/simulation.md): no crash, the tracker re-initialises after
// each fault, and the events stay well-formed JSON with the keys of docs/events.md.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "common/atomic_file.h"
#include "dataset/io.h"
#include "sim/simulator.h"
#include "support/scratch_dir.h"

namespace pointing {
namespace {

namespace fs = std::filesystem;

// What docs/events.md promises per event type (beyond type, frame, time_s, gesture).
const std::map<std::string, std::vector<std::string>>& EventKeys() {
  static const std::map<std::string, std::vector<std::string>> keys = {
      {"phase", {"phase", "previous"}},
      {"target_selected", {"target", "confidence", "angle_deg", "ray"}},
      {"guidance", {"ray"}},  // plus floor_point or direction
      {"cursor", {"screen", "u", "v", "u_m", "v_m", "point"}},
  };
  return keys;
}

struct Fault {
  std::string kind;
  double start_s = 0, end_s = 0;
};

std::vector<Fault> ReadFaults(const fs::path& csv) {
  std::istringstream in(ReadTextFile(csv));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "kind,start_s,end_s");
  std::vector<Fault> out;
  while (std::getline(in, line)) {
    Fault f;
    const auto a = line.find(','), b = line.find(',', a + 1);
    f.kind = line.substr(0, a);
    f.start_s = std::stod(line.substr(a + 1, b - a - 1));
    f.end_s = std::stod(line.substr(b + 1));
    out.push_back(f);
  }
  return out;
}

struct RobotRun {
  int exit_code = -1;
  fs::path take;
  std::vector<dataset::TrackRow> tracks;  // what the tracker gave, per frame
  std::vector<dataset::TrackRow> truth;
  std::vector<Fault> faults;
  std::vector<std::string> event_lines;
  std::string log;
};

// Renders one fault take as docs/simulation.md shows (1 subject, seed 2, 3 gestures, PNG) and
// runs pointing-robot on it.
RobotRun RenderAndRun(sim::Scenario scenario) {
  const std::string name(sim::ToString(scenario));
  // Everything the checks need is read into RobotRun below, so the renders go with `scratch`.
  const pointing::testing::ScratchDir scratch(name);
  const fs::path root = scratch.path();
  sim::SimulatorOptions options;
  options.subjects = 1;
  options.seed = 2;
  options.markers = false;
  options.cascade_takes = 1;
  options.gestures_per_take = 3;
  options.render = true;
  options.scenario = scenario;
  options.take_prefix = name + "_";
  sim::Simulator(options).Write(root);
  RobotRun run;
  run.take = root / "s01" / (name + "_01");
  const fs::path events = root / "events.jsonl", tracks = root / "robot_tracks.csv",
                 log = root / "robot.log";
  // POINTING_ROBOT (environment) runs another build of pointing-robot, e.g. an installed one.
  const char* robot = std::getenv("POINTING_ROBOT");
  const std::string command = std::string(robot != nullptr ? robot : POINTING_ROBOT_BIN) +
                              " --source recording:" + run.take.string() + " --scene " +
                              (root / "scene.yml").string() + " --events " + events.string() +
                              " --tracks " + tracks.string() + " 2> " + log.string();
  const int status = std::system(command.c_str());
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.log = fs::exists(log) ? ReadTextFile(log) : "";
  if (run.exit_code != 0) return run;
  run.tracks = dataset::ReadTracks(tracks);
  run.truth = dataset::ReadTracks(run.take / "tracks_gt.csv");
  run.faults = ReadFaults(run.take / "faults.csv");
  std::istringstream in(fs::exists(events) ? ReadTextFile(events) : "");
  for (std::string line; std::getline(in, line);) run.event_lines.push_back(line);
  return run;
}

void ExpectWellFormedEvents(const RobotRun& run) {
  std::int64_t last_frame = -1;
  const auto last = static_cast<std::int64_t>(run.truth.size()) - 1;
  for (const std::string& line : run.event_lines) {
    const nlohmann::json e = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    ASSERT_TRUE(e.is_object()) << line;
    ASSERT_TRUE(e.contains("type") && e["type"].is_string()) << line;
    const std::string type = e["type"];
    ASSERT_EQ(EventKeys().count(type), 1u) << line;
    for (const char* key : {"frame", "gesture"}) {
      ASSERT_TRUE(e.contains(key) && e[key].is_number_integer()) << key << ": " << line;
    }
    ASSERT_TRUE(e.contains("time_s") && e["time_s"].is_number()) << line;
    for (const std::string& key : EventKeys().at(type))
      EXPECT_TRUE(e.contains(key)) << key << ": " << line;
    if (type == "guidance") {
      EXPECT_TRUE(e.contains("floor_point") || e.contains("direction")) << line;
    }
    const std::int64_t frame = e["frame"];
    EXPECT_GE(frame, last_frame) << "events in frame order";
    EXPECT_LE(frame, last);
    last_frame = frame;
  }
}

// Time from `from_s` until the tracker reports `part` again (seconds); infinity if never.
double SecondsUntilObserved(const RobotRun& run, double from_s,
                            dataset::OptionalPoint dataset::TrackRow::*part) {
  for (const dataset::TrackRow& row : run.tracks) {
    if (row.time_s >= from_s && (row.*part).has_value()) return row.time_s - from_s;
  }
  return std::numeric_limits<double>::infinity();
}

// Re-initialisation bound after a fault ends: the face within 2 s, a hand within 3 s (the
// person stands in view then; the hands may rest against the body at first).
constexpr double kFaceBackS = 2.0, kHandBackS = 3.0;

class RuntimeFaults : public ::testing::TestWithParam<sim::Scenario> {};

TEST_P(RuntimeFaults, NoCrashWellFormedEventsAndTrackingComesBack) {
  const RobotRun run = RenderAndRun(GetParam());
  ASSERT_EQ(run.exit_code, 0) << run.log;
  ASSERT_EQ(run.tracks.size(), run.truth.size()) << "one tracker row per frame";
  ExpectWellFormedEvents(run);
  ASSERT_FALSE(run.faults.empty());
  for (const Fault& f : run.faults) {
    if (f.kind == "no_person") {
      // Nobody there: the tracker may glimpse a face-like patch, but not on most frames.
      int heads = 0;
      for (const auto& row : run.tracks) heads += row.head.has_value();
      EXPECT_LT(heads, static_cast<int>(run.tracks.size()) / 10) << "faces in an empty room";
      continue;
    }
    if (f.kind == "two_people") continue;  // the whole take; checked below
    const double face = SecondsUntilObserved(run, f.end_s, &dataset::TrackRow::head);
    const double left = SecondsUntilObserved(run, f.end_s, &dataset::TrackRow::left_hand);
    const double right = SecondsUntilObserved(run, f.end_s, &dataset::TrackRow::right_hand);
    EXPECT_LE(face, kFaceBackS) << f.kind << " ending at " << f.end_s << " s";
    EXPECT_LE(std::min(left, right), kHandBackS) << f.kind << " ending at " << f.end_s << " s";
  }
  if (GetParam() == sim::Scenario::kTwoPeople) {
    // The pointing person, not the bystander behind, is the one tracked: on frames with a face,
    // it is the pointing person's (within 0.3 m) on most of them.
    int faces = 0, right_person = 0;
    for (std::size_t k = 0; k < run.tracks.size(); ++k) {
      if (!run.tracks[k].head || !run.truth[k].head) continue;
      ++faces;
      right_person += (*run.tracks[k].head - *run.truth[k].head).norm() < 0.3;
    }
    EXPECT_GT(faces, static_cast<int>(run.tracks.size()) / 2);
    EXPECT_GT(right_person, faces * 8 / 10);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenarios, RuntimeFaults,
                         ::testing::Values(sim::Scenario::kCrossing, sim::Scenario::kLeaveView,
                                           sim::Scenario::kTwoPeople, sim::Scenario::kNoPerson,
                                           sim::Scenario::kFaceCovered,
                                           sim::Scenario::kDepthMissing),
                         [](const auto& info) { return std::string(sim::ToString(info.param)); });

}  // namespace
}  // namespace pointing
