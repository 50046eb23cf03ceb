// Issue 6 acceptance: `pointing-robot` with no arguments, on the shipped sample data/sample/,
// emits a target_selected with the right target for each labelled selection, a guidance within
// 0.5 m of each labelled floor point, and cursor events for the screen gesture.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dataset/io.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace pointing {
namespace {

struct Gesture {
  dataset::Task task = dataset::Task::kNone;
  std::string target;
  Eigen::Vector3d target_point = Eigen::Vector3d::Zero();
  std::int64_t first_frame = 0;  ///< first move_to / point_to frame
  std::int64_t last_frame = 0;   ///< last point_to frame
};

std::vector<json> RunRobot(const std::string& arguments, int* exit_code) {
  const std::string command = std::string(POINTING_ROBOT_BIN) + " " + arguments + " 2>/dev/null";
  FILE* pipe = ::popen(command.c_str(), "r");
  EXPECT_NE(pipe, nullptr);
  std::vector<json> events;
  std::string line;
  char buffer[4096];
  while (pipe && std::fgets(buffer, sizeof(buffer), pipe)) {
    line += buffer;
    if (line.empty() || line.back() != '\n') continue;
    events.push_back(json::parse(line));  // every line of stdout must be one JSON object
    line.clear();
  }
  const int status = pipe ? ::pclose(pipe) : -1;
  *exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return events;
}

std::map<std::int64_t, Gesture> LabelledGestures(const dataset::Take& take) {
  std::map<std::int64_t, Gesture> gestures;
  for (const auto& row : *take.labels) {
    if (row.phase == dataset::Phase::kNonGesture || !row.gesture) continue;
    auto [it, fresh] = gestures.try_emplace(*row.gesture);
    Gesture& g = it->second;
    if (fresh) {
      g.task = row.task;
      g.target = row.target;
      g.first_frame = row.frame;
    }
    if (row.target_point) g.target_point = *row.target_point;
    g.last_frame = row.frame;
  }
  return gestures;
}

TEST(PointingRobot, ShippedSampleGivesTheLabelledTasks) {
  const fs::path take_dir = fs::path(POINTING_SOURCE_DIR) / "data/sample/s01/take01";
  const dataset::Take take = dataset::ReadTake(take_dir, {.require_labels = true});
  const auto gestures = LabelledGestures(take);
  ASSERT_FALSE(gestures.empty());

  int exit_code = -1;
  const std::vector<json> events = RunRobot("", &exit_code);
  ASSERT_EQ(exit_code, 0);
  ASSERT_FALSE(events.empty());
  for (const auto& e : events) {
    ASSERT_TRUE(e.contains("type") && e.contains("frame") && e.contains("time_s")) << e.dump();
  }

  bool saw_selection = false, saw_guidance = false, saw_cursor = false;
  for (const auto& [id, g] : gestures) {
    // Decisions may come a little after the last labelled point_to frame (window latency).
    const std::int64_t from = g.first_frame, to = g.last_frame + 5;
    std::vector<const json*> in_gesture;
    for (const auto& e : events) {
      const std::int64_t f = e["frame"].get<std::int64_t>();
      if (f >= from && f <= to) in_gesture.push_back(&e);
    }
    auto of_type = [&](const char* type) {
      std::vector<const json*> out;
      for (const json* e : in_gesture) {
        if ((*e)["type"] == type) out.push_back(e);
      }
      return out;
    };
    switch (g.task) {
      case dataset::Task::kTargetSelection: {
        saw_selection = true;
        const auto selected = of_type("target_selected");
        ASSERT_FALSE(selected.empty())
            << "no target_selected for gesture " << id << " (" << g.target << ")";
        for (const json* e : selected) EXPECT_EQ((*e)["target"], g.target) << e->dump();
        break;
      }
      case dataset::Task::kRobotGuidance: {
        saw_guidance = true;
        const auto guidance = of_type("guidance");
        ASSERT_FALSE(guidance.empty()) << "no guidance for gesture " << id;
        const json& e = *guidance.front();
        ASSERT_TRUE(e.contains("floor_point")) << e.dump();
        const auto p = e["floor_point"]["camera"].get<std::vector<double>>();
        const double error_m = (Eigen::Vector3d(p[0], p[1], p[2]) - g.target_point).norm();
        EXPECT_LE(error_m, 0.5) << "guidance floor point " << error_m << " m from the label";
        break;
      }
      case dataset::Task::kVirtualMouse: {
        saw_cursor = true;
        EXPECT_FALSE(of_type("cursor").empty()) << "no cursor events for gesture " << id;
        // Sliding off the screen is not a command (EventGeneratorOptions::decide_after_cursor).
        EXPECT_TRUE(of_type("guidance").empty()) << "guidance in screen gesture " << id;
        EXPECT_TRUE(of_type("target_selected").empty()) << "selection in screen gesture " << id;
        break;
      }
      default:
        break;
    }
  }
  // The sample is meant to hold one gesture of each task.
  EXPECT_TRUE(saw_selection && saw_guidance && saw_cursor);
}

}  // namespace
}  // namespace pointing
