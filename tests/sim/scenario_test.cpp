// Runtime-fault takes (issue 9): each scenario's episodes do what docs/simulation.md says, in the
// truth, in tracks.csv and in the rendered images.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "common/atomic_file.h"
#include "dataset/io.h"
#include "sim/renderer.h"
#include "sim/simulator.h"
#include "support/scratch_dir.h"

namespace pointing::sim {
namespace {

namespace fs = std::filesystem;

SimulatorOptions FaultOptions(Scenario scenario) {
  SimulatorOptions o;
  o.subjects = 2;
  o.seed = 11;
  o.markers = false;
  o.cascade_takes = 1;
  o.gestures_per_take = 3;
  o.scenario = scenario;
  return o;
}

// Frames of a take whose time lies in [start_s, end_s).
std::vector<std::size_t> FramesIn(const SimulatedTake& take, double start_s, double end_s) {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < take.truth.size(); ++k) {
    if (take.truth[k].time_s >= start_s && take.truth[k].time_s < end_s) out.push_back(k);
  }
  return out;
}

TEST(Scenario, NamesRoundTripAndUnknownNamesThrow) {
  for (Scenario s :
       {Scenario::kNone, Scenario::kCrossing, Scenario::kLeaveView, Scenario::kTwoPeople,
        Scenario::kNoPerson, Scenario::kFaceCovered, Scenario::kDepthMissing}) {
    EXPECT_EQ(ParseScenario(ToString(s)), s);
  }
  EXPECT_THROW(ParseScenario("crossed"), std::invalid_argument);
}

TEST(Scenario, EveryFaultTakeHasOrderedEpisodesInsideTheTake) {
  for (Scenario s : {Scenario::kCrossing, Scenario::kLeaveView, Scenario::kTwoPeople,
                     Scenario::kNoPerson, Scenario::kFaceCovered, Scenario::kDepthMissing}) {
    const Simulator sim(FaultOptions(s));
    for (const TakeScript& script : sim.Scripts()) {
      EXPECT_EQ(script.scenario, s);
      ASSERT_FALSE(script.faults.empty()) << ToString(s);
      double last_end = 0;
      for (const FaultEpisode& f : script.faults) {
        EXPECT_LT(f.start_s, f.end_s) << f.kind;
        EXPECT_GE(f.start_s, last_end - 1e-9) << f.kind;
        EXPECT_LE(f.end_s, script.duration_s + 1e-9) << f.kind;
        last_end = f.end_s;
      }
      // Episodes sit between gestures, never inside one (so labels stay clean).
      for (const GestureSpec& g : script.gestures) {
        for (const FaultEpisode& f : script.faults) {
          if (f.kind == "two_people") continue;
          EXPECT_TRUE(f.end_s <= g.move_start_s + 1e-9 || f.start_s >= g.return_end_s - 1e-9)
              << ToString(s) << " " << f.kind << " overlaps gesture " << g.id;
        }
      }
    }
  }
}

TEST(Scenario, LeaveViewTakesThePersonOutOfTheImageAndBack) {
  const Simulator sim(FaultOptions(Scenario::kLeaveView));
  const StereoCameraModel& camera = sim.camera();
  int whole = 0, hand = 0;
  for (const TakeScript& script : sim.Scripts()) {
    const SimulatedTake take = sim.Simulate(script);
    for (const FaultEpisode& f : script.faults) {
      int outside = 0, hand_outside_face_inside = 0;
      for (std::size_t k : FramesIn(take, f.start_s, f.end_s)) {
        const auto& truth = take.truth[k];
        const bool head_in = camera.InImage(camera.Project(*truth.head));
        const bool hands_in = camera.InImage(camera.Project(*truth.left_hand)) &&
                              camera.InImage(camera.Project(*truth.right_hand));
        if (!head_in && !camera.InImage(camera.Project(*truth.left_hand)) &&
            !camera.InImage(camera.Project(*truth.right_hand))) {
          ++outside;
          // The tracker cannot report what is not in the image.
          EXPECT_FALSE(take.take.tracks[k].head.has_value());
        }
        if (head_in && !hands_in) ++hand_outside_face_inside;
      }
      if (f.kind == "leave_view") {
        EXPECT_GE(outside, 10) << "whole person out of view for >= 1 s at 10 fps";
        ++whole;
      } else {
        EXPECT_EQ(f.kind, "hand_out_of_view");
        EXPECT_GE(hand_outside_face_inside, 10);
        ++hand;
      }
      // Back in view after the episode.
      const auto after = FramesIn(take, f.end_s, f.end_s + 0.5);
      ASSERT_FALSE(after.empty());
      EXPECT_TRUE(camera.InImage(camera.Project(*take.truth[after.back()].head)));
    }
  }
  EXPECT_GE(whole, 2);
  EXPECT_GE(hand, 2);
}

TEST(Scenario, CrossingSwapsTheHandsInTheImage) {
  const Simulator sim(FaultOptions(Scenario::kCrossing));
  const StereoCameraModel& camera = sim.camera();
  int episodes = 0;
  for (const TakeScript& script : sim.Scripts()) {
    const SimulatedTake take = sim.Simulate(script);
    for (const FaultEpisode& f : script.faults) {
      // Facing the camera the person's left hand is on the image's right; crossed, it is not.
      int swapped = 0;
      for (std::size_t k : FramesIn(take, f.start_s, f.end_s)) {
        const double ul = camera.Project(*take.truth[k].left_hand).x();
        const double ur = camera.Project(*take.truth[k].right_hand).x();
        swapped += ul < ur;
      }
      EXPECT_GE(swapped, 5) << f.start_s;
      const auto before = FramesIn(take, f.start_s - 0.3, f.start_s);
      ASSERT_FALSE(before.empty());
      EXPECT_GT(camera.Project(*take.truth[before.front()].left_hand).x(),
                camera.Project(*take.truth[before.front()].right_hand).x());
      ++episodes;
    }
  }
  EXPECT_EQ(episodes, 6);  // 2 subjects x 3 (before gestures 2, 3 and after the last)
}

TEST(Scenario, FaceCoveredPutsAHandOnTheFaceInTheImage) {
  const Simulator sim(FaultOptions(Scenario::kFaceCovered));
  const StereoCameraModel& camera = sim.camera();
  for (const TakeScript& script : sim.Scripts()) {
    const SimulatedTake take = sim.Simulate(script);
    for (const FaultEpisode& f : script.faults) {
      int covered = 0;
      for (std::size_t k : FramesIn(take, f.start_s, f.end_s)) {
        const auto& truth = take.truth[k];
        const Eigen::Vector2d face = camera.Project(*truth.head);
        const double d = std::min((camera.Project(*truth.left_hand) - face).norm(),
                                  (camera.Project(*truth.right_hand) - face).norm());
        const bool in_front =
            std::min(truth.left_hand->z(), truth.right_hand->z()) < truth.head->z();
        // Within a third of the face's image height (0.2 m tall) and in front of it.
        covered += in_front && d < camera.focal_px * 0.2 / truth.head->z() / 3;
      }
      EXPECT_GE(covered, 15) << "covered for >= 1.5 s";
    }
  }
}

TEST(Scenario, NoPersonTakesAreEmpty) {
  const Simulator sim(FaultOptions(Scenario::kNoPerson));
  for (const TakeScript& script : sim.Scripts()) {
    const SimulatedTake take = sim.Simulate(script);
    EXPECT_TRUE(script.gestures.empty());
    ASSERT_EQ(take.take.tracks.size(), 151u);  // 15 s at 10 fps
    for (std::size_t k = 0; k < take.truth.size(); ++k) {
      EXPECT_FALSE(take.truth[k].head || take.truth[k].left_hand || take.truth[k].right_hand);
      EXPECT_FALSE(take.take.tracks[k].head || take.take.tracks[k].left_hand ||
                   take.take.tracks[k].right_hand);
      EXPECT_EQ((*take.take.labels)[k].phase, dataset::Phase::kNonGesture);
    }
  }
}

TEST(Scenario, DepthMissingHidesPartsInsideTheBlackRegion) {
  const Simulator sim(FaultOptions(Scenario::kDepthMissing));
  int black = 0, wall = 0;
  for (const TakeScript& script : sim.Scripts()) {
    const SimulatedTake take = sim.Simulate(script);
    for (const BlankRegion& b : script.blanks) {
      const auto frames = FramesIn(take, b.t0, b.t1);
      ASSERT_FALSE(frames.empty());
      for (std::size_t k : frames) {
        if (b.background_only) {
          EXPECT_TRUE(take.truth[k].head.has_value());
        } else {
          // The person stands in the black half: nothing of them is observed.
          EXPECT_FALSE(take.take.tracks[k].head.has_value()) << take.truth[k].time_s;
        }
      }
      ++(b.background_only ? wall : black);
    }
  }
  EXPECT_EQ(black, 4);
  EXPECT_EQ(wall, 2);
}

TEST(Scenario, RenderedFaultFramesShowTheFault) {
  const World world = MakeDefaultWorld();
  const StereoCameraModel camera = StereoCameraModel::ForResolution(320, 240);
  const Subject subject = MakeSubjects(1, 4)[0];
  const TakeScript two = MakeFaultTake(world, subject, "t", Scenario::kTwoPeople, 1, 9);
  ASSERT_EQ(two.bystanders.size(), 1u);
  Renderer renderer(world, camera, RenderOptions{}, 5);
  renderer.SetSubject(subject);
  renderer.SetBystanders({two.bystanders[0].subject});
  const BodyPose pose = EvaluatePose(two, 1.0), other = EvaluatePose(two.bystanders[0], 1.0);
  EXPECT_GT(other.root.z(), 4.3);
  RenderedFrame frame;
  renderer.RenderScene(&pose, {&other}, {}, &frame);
  EXPECT_GT(cv::countNonZero(frame.mask == kMaskOtherPerson), 100);
  EXPECT_GT(cv::countNonZero(frame.mask == kMaskFace), 50);
  // Nobody: the mask is all background.
  renderer.RenderScene(nullptr, {nullptr}, {}, &frame);
  EXPECT_EQ(cv::countNonZero(frame.mask), 0);
  // A black region: flat zeros in both images, labelled in the mask; a white wall: flat 235
  // around the person, the person still drawn.
  BlankRegion black;
  black.u0 = 0.5;
  renderer.RenderScene(&pose, {nullptr}, {black}, &frame);
  const cv::Rect right_half(160, 0, 160, 240);
  for (const cv::Mat& image : {frame.left, frame.right}) {
    EXPECT_EQ(cv::countNonZero(image(right_half).reshape(1)), 0);
  }
  EXPECT_EQ(cv::countNonZero(frame.mask(right_half) != kMaskNoTexture), 0);
  BlankRegion wall;
  wall.background_only = true;
  wall.grey = 235;
  renderer.RenderScene(&pose, {nullptr}, {wall}, &frame);
  cv::Mat gray;
  cv::extractChannel(frame.left, gray, 0);
  EXPECT_EQ(cv::countNonZero((gray != 235) & (frame.mask == kMaskBackground)), 0);
  EXPECT_GT(cv::countNonZero(frame.mask == kMaskFace), 50);
}

TEST(Scenario, WritesFaultsCsvAndTheScenarioInMeta) {
  const pointing::testing::ScratchDir scratch;
  const fs::path dir = scratch.path();
  SimulatorOptions o = FaultOptions(Scenario::kCrossing);
  o.subjects = 1;
  const Simulator sim(o);
  sim.Write(dir);
  const dataset::Dataset data = dataset::ReadDataset(dir);
  ASSERT_EQ(data.takes.size(), 1u);
  EXPECT_EQ(data.takes[0].meta->extra.at("scenario"), "crossing");
  const std::string faults = ReadTextFile(dir / "s01" / "cascade_01" / "faults.csv");
  EXPECT_EQ(faults.rfind("kind,start_s,end_s\ncrossing,", 0), 0u) << faults;
}

}  // namespace
}  // namespace pointing::sim
