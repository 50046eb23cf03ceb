// The recording format (docs/dataset-format.md): every example of the specification round-trips,
// and malformed files name the file, the line/column or key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/check.h"
#include "dataset/io.h"
#include "support/scratch_dir.h"

namespace fs = std::filesystem;

namespace pointing::dataset {
namespace {

void Write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// Expects a FileError whose message contains every fragment.
template <typename F>
void ExpectFileError(F&& f, std::initializer_list<std::string> fragments) {
  try {
    f();
    ADD_FAILURE() << "no exception";
  } catch (const FileError& e) {
    const std::string what = e.what();
    for (const auto& frag : fragments)
      EXPECT_NE(what.find(frag), std::string::npos) << what << " lacks " << frag;
  }
}

// The scene.yml example of the specification, verbatim.
constexpr const char* kSceneExample = R"(format_version: 1
floor: {point: [0.0, 1.3, 0.0], normal: [0.0, -1.0, 0.0]}   # camera 1.3 m above the floor
camera_pose: {height_m: 1.3, pitch_deg: 0.0}                 # optional; for robot-frame outputs
objects:
  - {id: tv, kind: screen, center: [1.6, 0.0, 0.8], size: [0.9, 0.55, 0.05], normal: [0, 0, 1], up: [0, -1, 0]}
  - {id: picture_frame, kind: object, center: [-2.2, -0.5, 2.0], size: [0.03, 0.3, 0.4]}
)";

constexpr const char* kTracks =
    "frame,time_s,head_x,head_y,head_z,left_hand_x,left_hand_y,left_hand_z,right_hand_x,right_hand_"
    "y,"
    "right_hand_z\n"
    "0,0.0,0.1,-0.3,3.0,,,,0.3,0.1,2.8\n"
    "1,0.1,0.1,-0.3,3.0,-0.2,0.2,2.9,0.35,0.0,2.7\n"
    "2,0.2,,,,-0.2,0.2,2.9,0.4,-0.1,2.6\n";

TEST(Scene, ReadsTheSpecificationExample) {
  const testing::ScratchDir scratch_d;
  const fs::path d = scratch_d.path();
  Write(d / "scene.yml", kSceneExample);
  const Scene s = ReadScene(d / "scene.yml");
  EXPECT_EQ(s.format_version, 1);
  EXPECT_TRUE(s.floor_point.isApprox(Eigen::Vector3d(0, 1.3, 0)));
  EXPECT_TRUE(s.floor_normal.isApprox(Eigen::Vector3d(0, -1, 0)));
  ASSERT_TRUE(s.camera_pose);
  EXPECT_DOUBLE_EQ(s.camera_pose->height_m, 1.3);
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].id, "tv");
  EXPECT_EQ(s.objects[0].kind, SceneObject::Kind::kScreen);
  EXPECT_TRUE(s.objects[0].size.isApprox(Eigen::Vector3d(0.9, 0.55, 0.05)));
  EXPECT_TRUE(s.objects[0].up.isApprox(Eigen::Vector3d(0, -1, 0)));
  EXPECT_EQ(s.objects[1].kind, SceneObject::Kind::kObject);
  EXPECT_EQ(s.Find("picture_frame"), &s.objects[1]);
  EXPECT_EQ(s.Find("sofa"), nullptr);
}

TEST(Scene, RoundTrips) {
  const testing::ScratchDir scratch_d;
  const fs::path d = scratch_d.path();
  Write(d / "a.yml", kSceneExample);
  const Scene a = ReadScene(d / "a.yml");
  WriteScene(d / "b.yml", a);
  const Scene b = ReadScene(d / "b.yml");
  ASSERT_EQ(b.objects.size(), a.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(a.objects[i].id, b.objects[i].id);
    EXPECT_TRUE(a.objects[i].center.isApprox(b.objects[i].center));
    EXPECT_TRUE(a.objects[i].size.isApprox(b.objects[i].size));
    EXPECT_EQ(a.objects[i].kind, b.objects[i].kind);
  }
  EXPECT_TRUE(b.camera_pose.has_value());
}

TEST(Scene, MalformedFilesNameTheKey) {
  const testing::ScratchDir scratch_d;
  const fs::path d = scratch_d.path();
  Write(d / "s.yml", "format_version: 2\n");
  ExpectFileError([&] { ReadScene(d / "s.yml"); }, {"s.yml", "format_version"});
  Write(d / "s.yml", "objects: []\n");
  ExpectFileError([&] { ReadScene(d / "s.yml"); }, {"format_version", "missing"});
  Write(d / "s.yml", "format_version: 1\nobjects:\n  - {id: a, center: [1, 2], size: [1, 1, 1]}\n");
  ExpectFileError([&] { ReadScene(d / "s.yml"); }, {"objects[0].center", "3 numbers"});
  Write(
      d / "s.yml",
      "format_version: 1\nobjects:\n  - {id: a, kind: sofa, center: [1, 2, 3], size: [1, 1, 1]}\n");
  ExpectFileError([&] { ReadScene(d / "s.yml"); }, {"objects[0].kind", "sofa"});
  Write(d / "s.yml",
        "format_version: 1\nobjects:\n  - {id: a, center: [1, 2, .nan], size: [1, 1, 1]}\n");
  ExpectFileError([&] { ReadScene(d / "s.yml"); }, {"objects[0].center[2]", "finite"});
  Write(d / "s.yml", "format_version: 1\nobjects: [\n");
  ExpectFileError([&] { ReadScene(d / "s.yml"); }, {"s.yml", "line", "YAML"});
  Write(d / "s.yml",
        "format_version: 1\nobjects:\n  - {id: a, center: [1, 2, 3], size: [1, 1, 1]}\n"
        "  - {id: a, center: [1, 2, 3], size: [1, 1, 1]}\n");
  ExpectFileError([&] { ReadScene(d / "s.yml"); }, {"objects[1].id", "duplicate"});
  // Missing keys and values of the wrong kind say what they got (common/yaml_reader.h).
  Write(d / "s.yml", "format_version: 1\nobjects:\n  - {id: a, size: [1, 1, 1]}\n");
  ExpectFileError([&] { ReadScene(d / "s.yml"); }, {"objects[0].center", "the key is missing"});
  Write(d / "s.yml", "format_version: 1\nfloor: {point: [0, 1, 0]}\n");
  ExpectFileError([&] { ReadScene(d / "s.yml"); }, {"floor.normal", "the key is missing"});
  Write(d / "s.yml", "format_version: 1\ncamera_pose: {height_m: [1]}\n");
  ExpectFileError([&] { ReadScene(d / "s.yml"); },
                  {"camera_pose.height_m", "expected a number, got a list"});
  Write(d / "s.yml", "format_version: 1\nobjects:\n  - {center: [1, 2, 3], size: [1, 1, 1]}\n");
  ExpectFileError([&] { ReadScene(d / "s.yml"); }, {"objects[0].id", "expected a string"});
}

TEST(Tracks, ReadsEmptyFieldsAsNotObserved) {
  const testing::ScratchDir scratch_d;
  const fs::path d = scratch_d.path();
  Write(d / "tracks.csv", kTracks);
  bool shoulders = true, elbows = true;
  const auto rows = ReadTracks(d / "tracks.csv", &shoulders, &elbows);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_FALSE(shoulders);
  EXPECT_FALSE(elbows);
  EXPECT_FALSE(rows[0].left_hand);
  ASSERT_TRUE(rows[0].right_hand);
  EXPECT_DOUBLE_EQ(rows[0].right_hand->z(), 2.8);
  EXPECT_FALSE(rows[2].head);
  EXPECT_DOUBLE_EQ(rows[1].time_s, 0.1);
}

TEST(Tracks, OptionalColumnsAndUnknownColumnsAndAnyOrder) {
  const testing::ScratchDir scratch_d;
  const fs::path d = scratch_d.path();
  Write(d / "tracks.csv",
        "time_s,frame,confidence,right_hand_x,right_hand_y,right_hand_z,head_x,head_y,head_z,left_"
        "hand_x,"
        "left_hand_y,left_hand_z,right_elbow_x,right_elbow_y,right_elbow_z\n"
        "0.5,7,0.9,1,2,3,4,5,6,,,,0.1,0.2,0.3\n");
  bool shoulders = true, elbows = false;
  const auto rows = ReadTracks(d / "tracks.csv", &shoulders, &elbows);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_FALSE(shoulders);
  EXPECT_TRUE(elbows);
  EXPECT_EQ(rows[0].frame, 7);
  EXPECT_TRUE(rows[0].right_hand->isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(rows[0].head->isApprox(Eigen::Vector3d(4, 5, 6)));
  EXPECT_TRUE(rows[0].right_elbow->isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
  EXPECT_FALSE(rows[0].left_elbow);
}

TEST(Tracks, RoundTripIsExact) {
  const testing::ScratchDir scratch_d;
  const fs::path d = scratch_d.path();
  std::vector<TrackRow> rows(2);
  rows[0].frame = 0;
  rows[0].time_s = 0.1 + 0.2;  // not exactly representable in short decimal
  rows[0].head = Eigen::Vector3d(1.0 / 3.0, -0.25, 2.9999999999);
  rows[0].right_shoulder = Eigen::Vector3d(0.2, 0.0, 3.0);
  rows[1].frame = 1;
  rows[1].time_s = 0.4;
  rows[1].left_hand = Eigen::Vector3d(-1e-7, 5, 6);
  WriteTracks(d / "t.csv", rows, {.shoulders = true, .elbows = false});
  bool shoulders = false;
  const auto back = ReadTracks(d / "t.csv", &shoulders);
  EXPECT_TRUE(shoulders);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].time_s, rows[0].time_s);
  EXPECT_EQ(*back[0].head, *rows[0].head);
  EXPECT_EQ(*back[0].right_shoulder, *rows[0].right_shoulder);
  EXPECT_FALSE(back[0].left_shoulder);
  EXPECT_EQ(*back[1].left_hand, *rows[1].left_hand);
}

TEST(Tracks, MalformedFilesNameLineAndColumn) {
  const testing::ScratchDir scratch_d;
  const fs::path d = scratch_d.path();
  Write(d / "tracks.csv",
        "frame,time_s,head_x,head_y,head_z,left_hand_x,left_hand_y,left_hand_z\n");
  ExpectFileError([&] { ReadTracks(d / "tracks.csv"); }, {"tracks.csv", "right_hand_x"});
  Write(d / "tracks.csv", std::string(kTracks) + "3,0.3,abc,0,0,,,,,,\n");
  ExpectFileError([&] { ReadTracks(d / "tracks.csv"); }, {"line 5", "column 3", "head_x", "abc"});
  Write(d / "tracks.csv", std::string(kTracks) + "3,0.3,1,,2,,,,,,\n");
  ExpectFileError([&] { ReadTracks(d / "tracks.csv"); }, {"line 5", "head_y"});
  Write(d / "tracks.csv", std::string(kTracks) + "3,0.15,,,,,,,,,\n");
  ExpectFileError([&] { ReadTracks(d / "tracks.csv"); }, {"line 5", "time_s", "increase"});
  Write(d / "tracks.csv", std::string(kTracks) + "3,0.3,1,2\n");
  ExpectFileError([&] { ReadTracks(d / "tracks.csv"); }, {"line 5", "11 fields"});
  Write(d / "tracks.csv", std::string(kTracks) + "3,inf,,,,,,,,,\n");
  ExpectFileError([&] { ReadTracks(d / "tracks.csv"); }, {"line 5", "finite"});
  Write(d / "tracks.csv", "");
  ExpectFileError([&] { ReadTracks(d / "tracks.csv"); }, {"empty"});
  ExpectFileError([&] { ReadTracks(d / "missing.csv"); }, {"missing.csv", "file not found"});
  // A folder opens as a stream and read as an empty file before the shared ReadTextFile.
  fs::create_directories(d / "folder.csv");
  ExpectFileError([&] { ReadTracks(d / "folder.csv"); }, {"folder.csv", "it is a folder"});
}

TEST(Labels, ReadsEveryPhaseTaskHandAndScale) {
  const testing::ScratchDir scratch_d;
  const fs::path d = scratch_d.path();
  Write(d / "labels.csv",
        "frame,phase,task,target,target_x,target_y,target_z,hand,scale,gesture\n"
        "0,non_gesture,none,,,,,none,none,\n"
        "1,move_to,target_selection,picture_frame,-2.2,-0.5,2.0,right,large,0\n"
        "2,point_to,target_selection,picture_frame,-2.2,-0.5,2.0,right,large,0\n"
        "3,point_to,robot_guidance,,0.5,1.3,2.0,left,small,1\n"
        "4,move_to,virtual_mouse,tv,1.6,0.0,0.775,right,large,2\n");
  const auto rows = ReadLabels(d / "labels.csv");
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0].phase, Phase::kNonGesture);
  EXPECT_FALSE(rows[0].target_point);
  EXPECT_FALSE(rows[0].gesture);
  EXPECT_EQ(rows[1].phase, Phase::kMoveTo);
  EXPECT_EQ(rows[2].phase, Phase::kPointTo);
  EXPECT_EQ(rows[2].task, Task::kTargetSelection);
  EXPECT_EQ(rows[2].target, "picture_frame");
  EXPECT_EQ(rows[3].task, Task::kRobotGuidance);
  EXPECT_EQ(rows[3].hand, Hand::kLeft);
  EXPECT_EQ(rows[3].scale, Scale::kSmall);
  EXPECT_EQ(*rows[3].gesture, 1);
  EXPECT_EQ(rows[4].task, Task::kVirtualMouse);
  EXPECT_TRUE(rows[4].target_point->isApprox(Eigen::Vector3d(1.6, 0.0, 0.775)));

  WriteLabels(d / "b.csv", rows);
  const auto back = ReadLabels(d / "b.csv");
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(back[i].phase, rows[i].phase);
    EXPECT_EQ(back[i].task, rows[i].task);
    EXPECT_EQ(back[i].target, rows[i].target);
    EXPECT_EQ(back[i].gesture, rows[i].gesture);
    EXPECT_EQ(back[i].target_point.has_value(), rows[i].target_point.has_value());
  }
}

TEST(Labels, UnknownPhaseIsNamed) {
  const testing::ScratchDir scratch_d;
  const fs::path d = scratch_d.path();
  Write(d / "labels.csv",
        "frame,phase,task,target,target_x,target_y,target_z,hand,scale\n"
        "0,pointing,none,,,,,none,none\n");
  ExpectFileError([&] { ReadLabels(d / "labels.csv"); },
                  {"labels.csv", "line 2", "phase", "pointing"});
  Write(d / "labels.csv",
        "frame,phase,task,target,target_x,target_y,target_z,hand\n"
        "0,non_gesture,none,,,,,none\n");
  ExpectFileError([&] { ReadLabels(d / "labels.csv"); }, {"scale"});
}

TEST(Frames, StereoAndRgbdColumns) {
  const testing::ScratchDir scratch_d;
  const fs::path d = scratch_d.path();
  Write(d / "frames.csv",
        "frame,time_s,left,right\n0,0.0,left/000000.png,right/000000.png\n1,0.1,left/"
        "000001.png,right/000001.png\n");
  FrameIndex f = ReadFrames(d / "frames.csv");
  EXPECT_FALSE(f.rgbd);
  ASSERT_EQ(f.rows.size(), 2u);
  EXPECT_EQ(f.rows[1].second, "right/000001.png");
  Write(d / "frames.csv", "frame,time_s,color,depth\n0,0.033,color/000000.png,depth/000000.png\n");
  f = ReadFrames(d / "frames.csv");
  EXPECT_TRUE(f.rgbd);
  EXPECT_EQ(f.rows[0].first, "color/000000.png");
  WriteFrames(d / "b.csv", f);
  EXPECT_TRUE(ReadFrames(d / "b.csv").rgbd);
  Write(d / "frames.csv", "frame,time_s,left,right\n0,0.0,/abs/a.png,right/a.png\n");
  ExpectFileError([&] { ReadFrames(d / "frames.csv"); }, {"relative"});
}

TEST(Meta, ReadsKnownAndFreeKeys) {
  const testing::ScratchDir scratch_d;
  const fs::path d = scratch_d.path();
  Write(
      d / "meta.yml",
      "subject: s01\nfps: 10\nhandedness: left\nheight_m: 1.72\nnotes: walked in from the left\n");
  const TakeMeta m = ReadMeta(d / "meta.yml");
  EXPECT_EQ(m.subject, "s01");
  EXPECT_DOUBLE_EQ(*m.fps, 10.0);
  EXPECT_EQ(m.handedness, Hand::kLeft);
  EXPECT_DOUBLE_EQ(*m.height_m, 1.72);
  EXPECT_EQ(m.extra.at("notes"), "walked in from the left");
  Write(d / "meta.yml", "fps: -3\n");
  ExpectFileError([&] { ReadMeta(d / "meta.yml"); }, {"meta.yml", "fps"});
}

TEST(Dataset, ReadsTakesAndAppliesSceneOverrides) {
  const testing::ScratchDir scratch_root;
  const fs::path root = scratch_root.path();
  Write(root / "scene.yml", kSceneExample);
  Write(root / "s02" / "take_b" / "tracks.csv", kTracks);
  Write(root / "s01" / "take_a" / "tracks.csv", kTracks);
  Write(root / "s01" / "take_a" / "labels.csv",
        "frame,phase,task,target,target_x,target_y,target_z,hand,scale\n"
        "0,non_gesture,none,,,,,none,none\n1,move_to,robot_guidance,,0,1.3,2,right,large\n"
        "2,point_to,robot_guidance,,0,1.3,2,right,large\n");
  Write(root / "s02" / "take_b" / "scene.yml", "format_version: 1\nobjects: []\n");
  Write(root / "s02" / "take_b" / "meta.yml", "subject: bob\n");
  Write(root / "notes" / "readme.txt", "not a take");
  const Dataset ds = ReadDataset(root);
  ASSERT_EQ(ds.takes.size(), 2u);
  EXPECT_EQ(ds.takes[0].subject, "bob");
  EXPECT_EQ(ds.takes[1].subject, "s01");
  EXPECT_TRUE(ds.takes[1].labels.has_value());
  EXPECT_FALSE(ds.takes[0].labels.has_value());
  EXPECT_EQ(ds.SceneOf(ds.takes[0]).objects.size(), 0u);
  EXPECT_EQ(ds.SceneOf(ds.takes[1]).objects.size(), 2u);
  EXPECT_EQ(ds.Subjects(), (std::vector<std::string>{"bob", "s01"}));
  ExpectFileError([&] { ReadDataset(root, {.require_labels = true}); }, {"take_b", "labels.csv"});
}

TEST(Take, LabelsMustReferToTrackedFrames) {
  const testing::ScratchDir scratch;
  const fs::path d = scratch.path() / "s" / "t";
  Write(d / "tracks.csv", kTracks);
  Write(d / "labels.csv",
        "frame,phase,task,target,target_x,target_y,target_z,hand,scale\n9,non_gesture,none,,,,,"
        "none,none\n");
  ExpectFileError([&] { ReadTake(d); }, {"labels.csv", "frame 9"});
}

TEST(Take, WriteTakeRoundTrips) {
  const testing::ScratchDir scratch;
  const fs::path d = scratch.path() / "s01" / "t0";
  Take take;
  take.dir = d;
  take.tracks.resize(3);
  for (int i = 0; i < 3; ++i) {
    take.tracks[i].frame = i;
    take.tracks[i].time_s = 0.1 * i;
    take.tracks[i].head = Eigen::Vector3d(0, -0.3, 3);
  }
  take.labels = std::vector<LabelRow>(3);
  for (int i = 0; i < 3; ++i) (*take.labels)[i].frame = i;
  take.meta = TakeMeta{
      .subject = "s01", .fps = 10.0, .handedness = Hand::kRight, .height_m = 1.8, .extra = {}};
  take.frames = FrameIndex{.rgbd = false, .rows = {{0, 0.0, "left/0.png", "right/0.png"}}};
  WriteTake(take);
  const Take back = ReadTake(d);
  EXPECT_EQ(back.subject, "s01");
  EXPECT_EQ(back.tracks.size(), 3u);
  EXPECT_EQ(back.labels->size(), 3u);
  EXPECT_EQ(back.meta->handedness, Hand::kRight);
  EXPECT_EQ(back.frames->rows.size(), 1u);
}

}  // namespace
}  // namespace pointing::dataset
