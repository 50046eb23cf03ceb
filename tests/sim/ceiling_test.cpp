// The aim ceiling: the simulated people's own aim lines scored like pointing-eval's rays.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/ceiling.h"
#include "sim/simulator.h"

namespace pointing::sim {
namespace {

SimulatorOptions OnePerson(double aim_bias_sd_deg, double forearm_bias_sd_deg) {
  SimulatorOptions o;
  o.subjects = 1;
  o.seed = 3;
  o.markers = false;
  o.cascade_takes = 2;
  o.subject.aim_bias_sd_deg = aim_bias_sd_deg;
  o.subject.forearm_bias_sd_deg = forearm_bias_sd_deg;
  return o;
}

const LineCeiling& Line(const CeilingResult& r, const char* scale, const char* line) {
  return r.groups.at("cascade").at(scale).at(line);
}

TEST(AimCeiling, UnbiasedPeopleAimAtTheTargetAndSelectEveryObject) {
  const Simulator simulator(OnePerson(0.0, 0.0));
  const CeilingResult r = AimCeiling(simulator);
  const LineCeiling& large = Line(r, "large", "aim");
  ASSERT_GT(large.target_frames, 20);
  ASSERT_GT(large.direction_frames, large.target_frames);
  EXPECT_LT(large.direction_error_deg, 0.5);  // tremor only
  EXPECT_DOUBLE_EQ(large.tsr, 1.0);
  const LineCeiling& small = Line(r, "small", "aim");
  ASSERT_GT(small.direction_frames, 5);
  EXPECT_LT(small.direction_error_deg, 0.5);
  // The hand centroid lies off the eye-fingertip line (palm offset): head-hand is worse.
  EXPECT_GT(Line(r, "large", "head_hand").direction_error_deg, large.direction_error_deg + 0.5);
}

TEST(AimCeiling, TheAimErrorIsThePersonsBias) {
  const Simulator simulator(OnePerson(3.0, 8.0));
  const Subject& s = simulator.subjects().front();
  const CeilingResult r = AimCeiling(simulator);
  // Bias rotates the eye-target direction by h about the body's up axis, then by v about the
  // horizontal axis: for these few degrees the angle is hypot(h, v) to within a few per cent.
  EXPECT_NEAR(Line(r, "large", "aim").direction_error_deg,
              std::hypot(s.aim_bias_h_deg, s.aim_bias_v_deg), 0.5);
  EXPECT_NEAR(Line(r, "small", "aim").direction_error_deg,
              std::hypot(s.forearm_bias_h_deg, s.forearm_bias_v_deg), 1.0);
}

// Eq. 3's floor: even the best of the 101 states leaves the grid's own error, a few degrees and
// well under a grid step (20 deg).
TEST(AimCeiling, TheBestGridStateLeavesTheGridError) {
  const CeilingResult r = AimCeiling(Simulator(OnePerson(0.0, 0.0)));
  const LineCeiling& best = Line(r, "large", "hmm_best_state");
  ASSERT_GT(best.direction_frames, 20);
  EXPECT_GT(best.direction_error_deg, 2.0);
  EXPECT_LT(best.direction_error_deg, 10.0);
  EXPECT_GT(best.direction_error_deg, Line(r, "large", "aim").direction_error_deg);
}

TEST(AimCeiling, PooledGroupsCountEveryFrameOnce) {
  SimulatorOptions o = OnePerson(3.0, 8.0);
  o.subjects = 2;
  o.markers = true;
  const CeilingResult r = AimCeiling(Simulator(o));
  std::int64_t frames = 0;
  for (const auto& [session, scales] : r.groups) {
    if (session == "all") continue;
    for (const auto& [scale, lines] : scales)
      if (scale != "all") frames += lines.at("aim").target_frames;
  }
  EXPECT_EQ(r.groups.at("all").at("all").at("aim").target_frames, frames);
  EXPECT_GT(r.groups.count("markers_test"), 0u);
}

TEST(AimCeiling, RejectsABadTolerance) {
  CeilingOptions options;
  options.task.angular_tolerance_deg = -1.0;
  EXPECT_THROW(AimCeiling(Simulator(OnePerson(3.0, 8.0)), options), std::invalid_argument);
}

}  // namespace
}  // namespace pointing::sim
