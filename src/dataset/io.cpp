#include "dataset/io.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <ostream>
#include <set>
#include <span>
#include <sstream>

#include "common/atomic_file.h"
#include "common/check.h"
#include "common/yaml_reader.h"
#include "dataset/csv.h"

namespace pointing::dataset {

namespace fs = std::filesystem;
using internal::CsvTable;
using internal::FormatDouble;
using internal::ReadCsv;

namespace {

constexpr const char* kParts[] = {"head",           "left_hand",  "right_hand", "left_shoulder",
                                  "right_shoulder", "left_elbow", "right_elbow"};

OptionalPoint* PartOf(TrackRow& row, int i) {
  switch (i) {
    case 0:
      return &row.head;
    case 1:
      return &row.left_hand;
    case 2:
      return &row.right_hand;
    case 3:
      return &row.left_shoulder;
    case 4:
      return &row.right_shoulder;
    case 5:
      return &row.left_elbow;
    default:
      return &row.right_elbow;
  }
}
const OptionalPoint& PartOf(const TrackRow& row, int i) {
  return *PartOf(const_cast<TrackRow&>(row), i);
}

struct PointColumns {
  int x = -1, y = -1, z = -1;
  bool present() const { return x >= 0; }
};

PointColumns FindPoint(const CsvTable& t, const std::string& prefix, bool required) {
  PointColumns c;
  const int x = t.Column(prefix + "_x"), y = t.Column(prefix + "_y"), z = t.Column(prefix + "_z");
  if (x < 0 && y < 0 && z < 0) {
    if (required) t.RequireColumn(prefix + "_x");
    return c;
  }
  c.x = t.RequireColumn(prefix + "_x");
  c.y = t.RequireColumn(prefix + "_y");
  c.z = t.RequireColumn(prefix + "_z");
  return c;
}

// All three empty -> not observed; all three set -> a point; a partial triple is an error.
OptionalPoint ReadPoint(const CsvTable& t, std::size_t row, const PointColumns& c) {
  if (!c.present()) return std::nullopt;
  const auto x = t.OptionalDouble(row, c.x), y = t.OptionalDouble(row, c.y),
             z = t.OptionalDouble(row, c.z);
  const int set = (x ? 1 : 0) + (y ? 1 : 0) + (z ? 1 : 0);
  if (set == 0) return std::nullopt;
  if (set != 3) {
    t.Fail(row, !x ? c.x : (!y ? c.y : c.z), "a point needs x, y and z, or all three empty");
  }
  return Eigen::Vector3d(*x, *y, *z);
}

void WritePoint(std::ostream& out, const OptionalPoint& p) {
  if (p) {
    out << ',' << FormatDouble(p->x()) << ',' << FormatDouble(p->y()) << ','
        << FormatDouble(p->z());
  } else {
    out << ",,,";
  }
}

std::string Quote(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

// --- YAML helpers: every error names the file and the key path. ---

// Keys are dotted paths ("objects[0].center"), as in every YAML file (common/yaml_reader.h).
[[noreturn]] void YamlFail(const std::string& file, const std::string& key,
                           const std::string& what) {
  YamlReader(file).Fail(key, what);
}

YAML::Node LoadYaml(const fs::path& path) { return LoadYamlFile(path).root; }

double YamlDouble(const std::string& file, const YAML::Node& node, const std::string& key) {
  return YamlReader(file).Finite(node, key);
}

Eigen::Vector3d YamlVec3(const std::string& file, const YAML::Node& node, const std::string& key) {
  Eigen::Vector3d v;
  YamlReader(file).Finite(node, key, std::span<double>(v.data(), 3));
  return v;
}

std::string YamlString(const std::string& file, const YAML::Node& node, const std::string& key) {
  std::string v;
  if (!node.IsDefined() || node.IsNull()) YamlFail(file, key, "expected a string, got nothing");
  YamlReader(file).Read(node, key, &v);
  return v;
}

Eigen::Vector3d UnitOrFail(const std::string& file, const Eigen::Vector3d& v,
                           const std::string& key) {
  const double n = v.norm();
  if (!(n > 1e-9)) YamlFail(file, key, "expected a non-zero vector");
  return v / n;
}

void CheckIncreasingTime(const CsvTable& t, const std::vector<double>& times, int time_column) {
  for (std::size_t i = 1; i < times.size(); ++i) {
    if (!(times[i] > times[i - 1])) {
      t.Fail(i, time_column,
             "time_s must increase from row to row (previous " + FormatDouble(times[i - 1]) +
                 ", this " + FormatDouble(times[i]) + ")");
    }
  }
}

void CheckIncreasingFrame(const CsvTable& t, const std::vector<std::int64_t>& frames, int column) {
  for (std::size_t i = 1; i < frames.size(); ++i) {
    if (!(frames[i] > frames[i - 1])) t.Fail(i, column, "frame numbers must increase");
  }
}

}  // namespace

std::vector<TrackRow> ReadTracks(const fs::path& csv, bool* has_shoulders, bool* has_elbows) {
  const CsvTable t = ReadCsv(csv);
  const int frame_c = t.RequireColumn("frame");
  const int time_c = t.RequireColumn("time_s");
  PointColumns cols[7];
  for (int i = 0; i < 7; ++i) cols[i] = FindPoint(t, kParts[i], i < 3);
  if (has_shoulders) *has_shoulders = cols[3].present() || cols[4].present();
  if (has_elbows) *has_elbows = cols[5].present() || cols[6].present();

  std::vector<TrackRow> rows(t.rows.size());
  std::vector<double> times(t.rows.size());
  std::vector<std::int64_t> frames(t.rows.size());
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    TrackRow& row = rows[r];
    row.frame = frames[r] = t.Int(r, frame_c);
    row.time_s = times[r] = t.Double(r, time_c);
    for (int i = 0; i < 7; ++i) *PartOf(row, i) = ReadPoint(t, r, cols[i]);
  }
  CheckIncreasingFrame(t, frames, frame_c);
  CheckIncreasingTime(t, times, time_c);
  return rows;
}

std::vector<LabelRow> ReadLabels(const fs::path& csv) {
  const CsvTable t = ReadCsv(csv);
  const int frame_c = t.RequireColumn("frame");
  const int phase_c = t.RequireColumn("phase");
  const int task_c = t.RequireColumn("task");
  const int target_c = t.RequireColumn("target");
  const PointColumns target_p = FindPoint(t, "target", true);
  const int hand_c = t.RequireColumn("hand");
  const int scale_c = t.RequireColumn("scale");
  const int gesture_c = t.Column("gesture");

  std::vector<LabelRow> rows(t.rows.size());
  std::vector<std::int64_t> frames(t.rows.size());
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    LabelRow& row = rows[r];
    row.frame = frames[r] = t.Int(r, frame_c);
    const auto phase = ParsePhase(t.Field(r, phase_c));
    if (!phase) {
      t.Fail(r, phase_c,
             "unknown phase '" + std::string(t.Field(r, phase_c)) +
                 "', expected non_gesture, move_to or point_to");
    }
    row.phase = *phase;
    const auto task = ParseTask(t.Field(r, task_c));
    if (!task) {
      t.Fail(r, task_c,
             "unknown task '" + std::string(t.Field(r, task_c)) +
                 "', expected none, target_selection, robot_guidance or virtual_mouse");
    }
    row.task = *task;
    row.target = std::string(t.Field(r, target_c));
    row.target_point = ReadPoint(t, r, target_p);
    const std::string_view hand_s = t.Field(r, hand_c);
    const auto hand = ParseHand(hand_s.empty() ? "none" : hand_s);
    if (!hand)
      t.Fail(r, hand_c, "unknown hand '" + std::string(hand_s) + "', expected left, right or none");
    row.hand = *hand;
    const std::string_view scale_s = t.Field(r, scale_c);
    const auto scale = ParseScale(scale_s.empty() ? "none" : scale_s);
    if (!scale) {
      t.Fail(r, scale_c,
             "unknown scale '" + std::string(scale_s) + "', expected large, small or none");
    }
    row.scale = *scale;
    if (gesture_c >= 0 && !t.Field(r, gesture_c).empty()) row.gesture = t.Int(r, gesture_c);
  }
  CheckIncreasingFrame(t, frames, frame_c);
  return rows;
}

FrameIndex ReadFrames(const fs::path& csv) {
  const CsvTable t = ReadCsv(csv);
  FrameIndex index;
  const int frame_c = t.RequireColumn("frame");
  const int time_c = t.RequireColumn("time_s");
  int a = t.Column("left"), b = t.Column("right");
  if (a < 0 && b < 0 && (t.Column("color") >= 0 || t.Column("depth") >= 0)) {
    index.rgbd = true;
    a = t.RequireColumn("color");
    b = t.RequireColumn("depth");
  } else {
    a = t.RequireColumn("left");
    b = t.RequireColumn("right");
  }
  std::vector<double> times(t.rows.size());
  std::vector<std::int64_t> frames(t.rows.size());
  index.rows.resize(t.rows.size());
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    FrameRow& row = index.rows[r];
    row.frame = frames[r] = t.Int(r, frame_c);
    row.time_s = times[r] = t.Double(r, time_c);
    row.first = std::string(t.Field(r, a));
    row.second = std::string(t.Field(r, b));
    if (row.first.empty()) t.Fail(r, a, "expected an image path");
    if (row.second.empty()) t.Fail(r, b, "expected an image path");
    if (fs::path(row.first).is_absolute() || fs::path(row.second).is_absolute()) {
      t.Fail(r, a, "image paths must be relative to the take folder");
    }
  }
  CheckIncreasingFrame(t, frames, frame_c);
  CheckIncreasingTime(t, times, time_c);
  return index;
}

TakeMeta ReadMeta(const fs::path& yml) {
  const std::string file = yml.string();
  const YAML::Node root = LoadYaml(yml);
  TakeMeta meta;
  if (root.IsNull()) return meta;
  if (!root.IsMap()) throw FileError(file, "", "expected a YAML mapping");
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    const YAML::Node& v = kv.second;
    if (key == "subject") {
      meta.subject = YamlString(file, v, key);
    } else if (key == "fps") {
      meta.fps = YamlDouble(file, v, key);
      if (!(*meta.fps > 0)) YamlFail(file, key, "expected a positive frame rate");
    } else if (key == "handedness") {
      const auto h = ParseHand(YamlString(file, v, key));
      if (!h) YamlFail(file, key, "expected left, right or none");
      meta.handedness = *h;
    } else if (key == "height_m") {
      meta.height_m = YamlDouble(file, v, key);
      if (!(*meta.height_m > 0 && *meta.height_m < 3))
        YamlFail(file, key, "expected a height in metres");
    } else if (v.IsScalar()) {
      meta.extra[key] = v.Scalar();
    } else {
      std::ostringstream ss;
      ss << v;
      meta.extra[key] = ss.str();
    }
  }
  return meta;
}

Scene ReadScene(const fs::path& yml) {
  const std::string file = yml.string();
  const YAML::Node root = LoadYaml(yml);
  if (!root.IsMap()) throw FileError(file, "", "expected a YAML mapping");
  Scene scene;
  if (!root["format_version"]) YamlFail(file, "format_version", "missing (expected 1)");
  const double version = YamlDouble(file, root["format_version"], "format_version");
  if (version != 1) YamlFail(file, "format_version", "unsupported version, expected 1");
  scene.format_version = 1;
  if (const YAML::Node floor = root["floor"]) {
    if (!floor.IsMap()) YamlFail(file, "floor", "expected a mapping with point and normal");
    scene.floor_point = YamlVec3(file, floor["point"], "floor.point");
    scene.floor_normal =
        UnitOrFail(file, YamlVec3(file, floor["normal"], "floor.normal"), "floor.normal");
  }
  if (const YAML::Node pose = root["camera_pose"]) {
    if (!pose.IsMap())
      YamlFail(file, "camera_pose", "expected a mapping with height_m and pitch_deg");
    CameraPose p;
    p.height_m = YamlDouble(file, pose["height_m"], "camera_pose.height_m");
    if (pose["pitch_deg"])
      p.pitch_deg = YamlDouble(file, pose["pitch_deg"], "camera_pose.pitch_deg");
    scene.camera_pose = p;
  }
  if (const YAML::Node objects = root["objects"]) {
    if (!objects.IsSequence()) YamlFail(file, "objects", "expected a list");
    std::set<std::string> ids;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const std::string key = "objects[" + std::to_string(i) + "]";
      const YAML::Node o = objects[i];
      if (!o.IsMap()) YamlFail(file, key, "expected a mapping");
      SceneObject obj;
      obj.id = YamlString(file, o["id"], key + ".id");
      if (obj.id.empty()) YamlFail(file, key + ".id", "expected a non-empty id");
      if (!ids.insert(obj.id).second) YamlFail(file, key + ".id", "duplicate id '" + obj.id + "'");
      const std::string kind = o["kind"] ? YamlString(file, o["kind"], key + ".kind") : "object";
      if (kind == "object") {
        obj.kind = SceneObject::Kind::kObject;
      } else if (kind == "screen") {
        obj.kind = SceneObject::Kind::kScreen;
      } else {
        YamlFail(file, key + ".kind", "unknown kind '" + kind + "', expected object or screen");
      }
      obj.center = YamlVec3(file, o["center"], key + ".center");
      obj.size = YamlVec3(file, o["size"], key + ".size");
      if ((obj.size.array() < 0).any()) YamlFail(file, key + ".size", "sizes must be >= 0");
      if (o["normal"])
        obj.normal =
            UnitOrFail(file, YamlVec3(file, o["normal"], key + ".normal"), key + ".normal");
      if (o["up"]) obj.up = UnitOrFail(file, YamlVec3(file, o["up"], key + ".up"), key + ".up");
      if (obj.kind == SceneObject::Kind::kScreen && std::abs(obj.normal.dot(obj.up)) > 1e-3) {
        YamlFail(file, key + ".up", "a screen's up must be perpendicular to its normal");
      }
      scene.objects.push_back(std::move(obj));
    }
  }
  return scene;
}

void WriteTracks(const fs::path& csv, const std::vector<TrackRow>& rows,
                 const TrackWriteOptions& options) {
  WriteFileAtomically(csv, [&](std::ostream& out) {
    out << "frame,time_s";
    for (int i = 0; i < 7; ++i) {
      if ((i == 3 || i == 4) && !options.shoulders) continue;
      if ((i == 5 || i == 6) && !options.elbows) continue;
      out << ',' << kParts[i] << "_x," << kParts[i] << "_y," << kParts[i] << "_z";
    }
    out << '\n';
    for (const auto& row : rows) {
      out << row.frame << ',' << FormatDouble(row.time_s);
      for (int i = 0; i < 7; ++i) {
        if ((i == 3 || i == 4) && !options.shoulders) continue;
        if ((i == 5 || i == 6) && !options.elbows) continue;
        WritePoint(out, PartOf(row, i));
      }
      out << '\n';
    }
  });
}

void WriteLabels(const fs::path& csv, const std::vector<LabelRow>& rows) {
  const bool gestures = std::any_of(rows.begin(), rows.end(),
                                    [](const LabelRow& r) { return r.gesture.has_value(); });
  WriteFileAtomically(csv, [&](std::ostream& out) {
    out << "frame,phase,task,target,target_x,target_y,target_z,hand,scale";
    if (gestures) out << ",gesture";
    out << '\n';
    for (const auto& r : rows) {
      out << r.frame << ',' << ToString(r.phase) << ',' << ToString(r.task) << ','
          << Quote(r.target);
      WritePoint(out, r.target_point);
      out << ',' << ToString(r.hand) << ',' << ToString(r.scale);
      if (gestures) {
        out << ',';
        if (r.gesture) out << *r.gesture;
      }
      out << '\n';
    }
  });
}

void WriteFrames(const fs::path& csv, const FrameIndex& frames) {
  WriteFileAtomically(csv, [&](std::ostream& out) {
    out << (frames.rgbd ? "frame,time_s,color,depth\n" : "frame,time_s,left,right\n");
    for (const auto& r : frames.rows) {
      out << r.frame << ',' << FormatDouble(r.time_s) << ',' << Quote(r.first) << ','
          << Quote(r.second) << '\n';
    }
  });
}

void WriteMeta(const fs::path& yml, const TakeMeta& meta) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  if (!meta.subject.empty()) e << YAML::Key << "subject" << YAML::Value << meta.subject;
  if (meta.fps) e << YAML::Key << "fps" << YAML::Value << *meta.fps;
  if (meta.handedness != Hand::kNone) {
    e << YAML::Key << "handedness" << YAML::Value << std::string(ToString(meta.handedness));
  }
  if (meta.height_m) e << YAML::Key << "height_m" << YAML::Value << *meta.height_m;
  for (const auto& [k, v] : meta.extra) e << YAML::Key << k << YAML::Value << v;
  e << YAML::EndMap;
  WriteFileAtomically(yml, std::string(e.c_str()) + "\n");
}

namespace {
void EmitVec(YAML::Emitter& e, const Eigen::Vector3d& v) {
  e << YAML::Flow << YAML::BeginSeq << v.x() << v.y() << v.z() << YAML::EndSeq;
}
}  // namespace

void WriteScene(const fs::path& yml, const Scene& scene) {
  YAML::Emitter e;
  e.SetDoublePrecision(9);
  e << YAML::BeginMap;
  e << YAML::Key << "format_version" << YAML::Value << 1;
  e << YAML::Key << "floor" << YAML::Value << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "point" << YAML::Value;
  EmitVec(e, scene.floor_point);
  e << YAML::Key << "normal" << YAML::Value;
  EmitVec(e, scene.floor_normal);
  e << YAML::EndMap;
  if (scene.camera_pose) {
    e << YAML::Key << "camera_pose" << YAML::Value << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "height_m" << YAML::Value << scene.camera_pose->height_m;
    e << YAML::Key << "pitch_deg" << YAML::Value << scene.camera_pose->pitch_deg;
    e << YAML::EndMap;
  }
  e << YAML::Key << "objects" << YAML::Value << YAML::BeginSeq;
  for (const auto& o : scene.objects) {
    e << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "id" << YAML::Value << o.id;
    e << YAML::Key << "kind" << YAML::Value
      << (o.kind == SceneObject::Kind::kScreen ? "screen" : "object");
    e << YAML::Key << "center" << YAML::Value;
    EmitVec(e, o.center);
    e << YAML::Key << "size" << YAML::Value;
    EmitVec(e, o.size);
    if (o.kind == SceneObject::Kind::kScreen) {
      e << YAML::Key << "normal" << YAML::Value;
      EmitVec(e, o.normal);
      e << YAML::Key << "up" << YAML::Value;
      EmitVec(e, o.up);
    }
    e << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  WriteFileAtomically(yml, std::string(e.c_str()) + "\n");
}

Take ReadTake(const fs::path& dir, const ReadOptions& options) {
  Take take;
  take.dir = dir;
  take.name = dir.filename().string();
  if (take.name.empty()) take.name = dir.parent_path().filename().string();
  if (!fs::is_directory(dir)) throw FileError(dir.string(), "", "not a take folder");
  take.tracks = ReadTracks(dir / "tracks.csv", &take.has_shoulders, &take.has_elbows);
  if (fs::exists(dir / "meta.yml")) take.meta = ReadMeta(dir / "meta.yml");
  take.subject = take.meta && !take.meta->subject.empty()
                     ? take.meta->subject
                     : fs::absolute(dir).lexically_normal().parent_path().filename().string();
  if (fs::exists(dir / "labels.csv")) {
    take.labels = ReadLabels(dir / "labels.csv");
    std::set<std::int64_t> frames;
    for (const auto& r : take.tracks) frames.insert(r.frame);
    for (std::size_t i = 0; i < take.labels->size(); ++i) {
      if (!frames.count((*take.labels)[i].frame)) {
        throw FileError(
            (dir / "labels.csv").string(), "line " + std::to_string(i + 2),
            "frame " + std::to_string((*take.labels)[i].frame) + " is not in tracks.csv");
      }
    }
  } else if (options.require_labels) {
    throw FileError((dir / "labels.csv").string(), "", "missing (labels are required here)");
  }
  if (fs::exists(dir / "frames.csv")) take.frames = ReadFrames(dir / "frames.csv");
  if (fs::exists(dir / "scene.yml")) take.scene = ReadScene(dir / "scene.yml");
  take.has_calibration = fs::exists(dir / "calibration.yml");
  return take;
}

Dataset ReadDataset(const fs::path& root, const ReadOptions& options) {
  Dataset dataset;
  dataset.root = root;
  if (!fs::is_directory(root)) throw FileError(root.string(), "", "not a dataset folder");
  dataset.scene = ReadScene(root / "scene.yml");
  std::vector<fs::path> take_dirs;
  for (const auto& subject : fs::directory_iterator(root)) {
    if (!subject.is_directory()) continue;
    for (const auto& take : fs::directory_iterator(subject.path())) {
      if (take.is_directory() && fs::exists(take.path() / "tracks.csv"))
        take_dirs.push_back(take.path());
    }
  }
  std::sort(take_dirs.begin(), take_dirs.end());
  for (const auto& d : take_dirs) {
    Take take = ReadTake(d, options);
    dataset.takes.push_back(std::move(take));
  }
  std::stable_sort(dataset.takes.begin(), dataset.takes.end(), [](const Take& a, const Take& b) {
    return a.subject != b.subject ? a.subject < b.subject : a.name < b.name;
  });
  return dataset;
}

void WriteTake(const Take& take, const TrackWriteOptions& options) {
  fs::create_directories(take.dir);
  WriteTracks(take.dir / "tracks.csv", take.tracks, options);
  if (take.labels) WriteLabels(take.dir / "labels.csv", *take.labels);
  if (take.meta) WriteMeta(take.dir / "meta.yml", *take.meta);
  if (take.frames) WriteFrames(take.dir / "frames.csv", *take.frames);
  if (take.scene) WriteScene(take.dir / "scene.yml", *take.scene);
}

}  // namespace pointing::dataset
