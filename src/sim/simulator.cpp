#include "sim/simulator.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "common/atomic_file.h"
#include "common/check.h"
#include "dataset/io.h"
#include "sim/random.h"

namespace pointing::sim {
namespace {

constexpr std::uint64_t kNoiseKey = 0x4e4f495345ULL;  // "NOISE"

std::uint64_t TakeKey(const TakeScript& script) {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a of the take name
  for (char c : script.name) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
  return h;
}

// faults.csv: one row per fault episode of the take.
void WriteFaults(const std::filesystem::path& path, const TakeScript& script) {
  std::ostringstream csv;
  csv << "kind,start_s,end_s\n";
  char line[128];
  for (const FaultEpisode& f : script.faults) {
    std::snprintf(line, sizeof(line), "%s,%.4f,%.4f\n", f.kind.c_str(), f.start_s, f.end_s);
    csv << line;
  }
  WriteFileAtomically(path, csv.str());
}

}  // namespace

bool SimulatorOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why != nullptr) *why = m;
    return false;
  };
  if (subjects < 1) return fail("--subjects must be >= 1 (got " + std::to_string(subjects) + ")");
  if (!(fps > 0.5 && fps <= 240)) return fail("--fps must be in (0.5, 240] frames/s");
  if (resolution != "320x240" && resolution != "640x480")
    return fail("unknown --resolution '" + resolution + "' (expected 320x240 or 640x480)");
  if (cascade_takes < 0) return fail("--takes must be >= 0");
  if (gestures_per_take < 0) return fail("--gestures-per-take must be >= 0");
  if (take_prefix.empty() || take_prefix.find_first_of("/\\.") != std::string::npos)
    return fail("--take-prefix must be a plain folder name prefix");
  if (!markers && cascade_takes == 0) return fail("nothing to simulate: no markers and no takes");
  if (image_format != "png" && image_format != "jpg")
    return fail("unknown --image-format '" + image_format + "' (expected png or jpg)");
  if (tracking.disparity_sigma_px < 0 || tracking.lateral_sigma_px < 0)
    return fail("noise sigmas must be >= 0");
  for (const auto& [name, lo, hi] :
       {std::tuple{"hand_blob_offset", tracking.min_hand_blob_offset_m,
                   tracking.max_hand_blob_offset_m},
        std::tuple{"hand_surface_offset", tracking.min_hand_surface_offset_m,
                   tracking.max_hand_surface_offset_m},
        std::tuple{"face_blob_offset", tracking.min_face_blob_offset_m,
                   tracking.max_face_blob_offset_m},
        std::tuple{"face_depth_offset", tracking.min_face_depth_offset_m,
                   tracking.max_face_depth_offset_m}}) {
    if (!(lo <= hi))
      return fail(std::string("tracking noise: min_") + name + "_m must be <= max_" + name +
                  "_m (got " + std::to_string(lo) + " > " + std::to_string(hi) + ")");
  }
  if (tracking.base_rate_hz != 0) {
    const double ratio = tracking.base_rate_hz / fps;
    if (!(ratio >= 1 - 1e-9) || std::abs(ratio - std::round(ratio)) > 1e-9)
      return fail("--noise-base-rate must be 0 or a whole multiple of --fps (got " +
                  std::to_string(tracking.base_rate_hz) + " Hz at " + std::to_string(fps) +
                  " frames/s)");
  }
  return true;
}

std::string SimulationSummary::ToJson() const {
  nlohmann::ordered_json j;
  j["subjects"] = subjects;
  j["takes"] = takes;
  j["frames"] = frames;
  j["rendered_frames"] = rendered_frames;
  j["gestures"] = gestures;
  j["stage1_gestures"] = stage1_gestures;
  j["stage2_gestures"] = stage2_gestures;
  j["frames_per_phase"] = frames_per_phase;
  j["gestures_per_scale"] = gestures_per_scale;
  j["gestures_per_task"] = gestures_per_task;
  j["seconds"] = std::round(seconds * 1000) / 1000;
  return j.dump();
}

std::string SimulationSummary::BriefReport() const {
  std::ostringstream s;
  s << subjects << " subjects, " << takes << " takes, " << frames << " frames, " << gestures
    << " gestures (stage 1: " << stage1_gestures << ", stage 2: " << stage2_gestures << ") in "
    << seconds << " s";
  return s.str();
}

Simulator::Simulator(SimulatorOptions options) : options_(std::move(options)) {
  std::string why;
  if (!options_.IsValid(&why)) throw std::invalid_argument(why);
  world_ = MakeDefaultWorld();
  camera_ = StereoCameraModel::FromString(options_.resolution);
  subjects_ = MakeSubjects(options_.subjects, options_.seed, options_.subject);
}

std::vector<TakeScript> Simulator::Scripts() const {
  std::vector<TakeScript> scripts;
  for (const Subject& s : subjects_) {
    const auto i = static_cast<std::uint64_t>(s.index);
    if (options_.markers) {
      for (Session session :
           {Session::kMarkersLarge, Session::kMarkersSmall, Session::kMarkersTest}) {
        const std::uint64_t seed = DeriveSeed(
            options_.seed, {0x4d41524bULL /*MARK*/, i, static_cast<std::uint64_t>(session)});
        scripts.push_back(MakeMarkerTake(world_, s, session, seed, options_.motion));
      }
    }
    for (int c = 0; c < options_.cascade_takes; ++c) {
      char number[16];
      std::snprintf(number, sizeof(number), "%02d", c + 1);
      const std::string name = options_.take_prefix + number;
      const std::uint64_t seed =
          DeriveSeed(options_.seed, {0x43415343ULL /*CASC*/, i, static_cast<std::uint64_t>(c)});
      scripts.push_back(
          options_.scenario == Scenario::kNone
              ? MakeCascadeTake(world_, s, name, options_.gestures_per_take, seed, options_.motion)
              : MakeFaultTake(world_, s, name, options_.scenario, options_.gestures_per_take, seed,
                              options_.motion));
    }
  }
  return scripts;
}

SimulatedTake Simulator::Simulate(const TakeScript& script) const {
  SimulatedTake out;
  out.script = script;
  const Subject& subject = script.subject;
  const auto frames =
      static_cast<std::int64_t>(std::floor(script.duration_s * options_.fps + 1e-9)) + 1;
  TrackingNoise noise(
      options_.tracking, camera_, subject,
      DeriveSeed(options_.noise_seed.value_or(options_.seed),
                 {kNoiseKey, static_cast<std::uint64_t>(subject.index), TakeKey(script)}));
  dataset::Take& take = out.take;
  take.subject = subject.id;
  take.name = script.name;
  take.tracks.reserve(frames);
  out.truth.reserve(frames);
  out.poses.reserve(frames);
  std::vector<dataset::LabelRow> labels;
  labels.reserve(frames);
  out.bystander_poses.resize(script.bystanders.size());
  for (std::int64_t k = 0; k < frames; ++k) {
    const double t = static_cast<double>(k) / options_.fps;
    for (std::size_t b = 0; b < script.bystanders.size(); ++b)
      out.bystander_poses[b].push_back(EvaluatePose(script.bystanders[b], t));
    BodyPose pose = EvaluatePose(script, t);
    dataset::TrackRow truth;
    truth.frame = k;
    truth.time_s = t;
    truth.head = pose.face;
    truth.left_hand = pose.left.hand;
    truth.right_hand = pose.right.hand;
    truth.left_shoulder = pose.left.shoulder;
    truth.right_shoulder = pose.right.shoulder;
    truth.left_elbow = pose.left.elbow;
    truth.right_elbow = pose.right.elbow;
    dataset::TrackRow row;
    row.frame = k;
    row.time_s = t;
    if (options_.noise) {
      const TrackedParts seen = noise.Observe(pose, t);
      row.head = seen.head;
      row.left_hand = seen.left_hand;
      row.right_hand = seen.right_hand;
      if (options_.joints) {
        row.left_shoulder = seen.left_shoulder;
        row.right_shoulder = seen.right_shoulder;
        row.left_elbow = seen.left_elbow;
        row.right_elbow = seen.right_elbow;
      }
    } else {
      row = truth;
      if (!options_.joints) {
        row.left_shoulder = row.right_shoulder = row.left_elbow = row.right_elbow = std::nullopt;
      }
    }
    if (!script.person_present) {  // nobody: nothing observed, no truth
      dataset::TrackRow empty;
      empty.frame = k;
      empty.time_s = t;
      truth = row = empty;
    }
    HideBlanked(script, t, &row);
    dataset::LabelRow label = EvaluateLabel(script, t);
    label.frame = k;
    take.tracks.push_back(row);
    out.truth.push_back(truth);
    labels.push_back(std::move(label));
    out.poses.push_back(std::move(pose));
  }
  take.labels = std::move(labels);
  dataset::TakeMeta meta;
  meta.subject = subject.id;
  meta.fps = options_.fps;
  meta.handedness = subject.handedness;
  meta.height_m = std::round(subject.height_m * 1000) / 1000;
  meta.extra["generator"] = "pointing-sim";
  meta.extra["session"] = std::string(ToString(script.session));
  meta.extra["seed"] = std::to_string(options_.seed);
  if (options_.noise_seed) meta.extra["noise_seed"] = std::to_string(*options_.noise_seed);
  if (options_.tracking.base_rate_hz > 0)
    meta.extra["noise_base_rate_hz"] = std::to_string(options_.tracking.base_rate_hz);
  meta.extra["resolution"] = options_.resolution;
  meta.extra["noise"] = options_.noise ? "tracker" : "none";
  if (script.scenario != Scenario::kNone)
    meta.extra["scenario"] = std::string(ToString(script.scenario));
  take.meta = meta;
  if (script.own_scene) take.scene = script.scene;
  take.has_shoulders = take.has_elbows = options_.joints;
  return out;
}

void Simulator::WriteTake(const std::filesystem::path& root, const SimulatedTake& simulated) const {
  dataset::Take take = simulated.take;
  take.dir = root / take.subject / take.name;
  std::filesystem::create_directories(take.dir);
  if (options_.render) RenderTake(take.dir, simulated, &take);
  dataset::TrackWriteOptions track_options;
  track_options.shoulders = track_options.elbows = options_.joints;
  dataset::WriteTake(take, track_options);
  dataset::TrackWriteOptions all;
  all.shoulders = all.elbows = true;
  dataset::WriteTracks(take.dir / "tracks_gt.csv", simulated.truth, all);
  if (!simulated.script.faults.empty()) WriteFaults(take.dir / "faults.csv", simulated.script);
}

void Simulator::HideBlanked(const TakeScript& script, double time_s, dataset::TrackRow* row) const {
  for (const BlankRegion& b : script.blanks) {
    if (b.background_only || time_s < b.t0 || time_s >= b.t1) continue;
    for (dataset::OptionalPoint* part :
         {&row->head, &row->left_hand, &row->right_hand, &row->left_shoulder, &row->right_shoulder,
          &row->left_elbow, &row->right_elbow}) {
      if (!part->has_value() || (**part).z() <= 0) continue;
      const Eigen::Vector2d uv = camera_.Project(**part);
      const double fu = uv.x() / camera_.width_px, fv = uv.y() / camera_.height_px;
      if (fu >= b.u0 && fu < b.u1 && fv >= b.v0 && fv < b.v1) part->reset();
    }
  }
}

SimulationSummary Simulator::Write(const std::filesystem::path& root) const {
  const auto start = std::chrono::steady_clock::now();
  std::error_code ec;
  std::filesystem::create_directories(root, ec);
  if (ec || !std::filesystem::is_directory(root)) {
    throw FileError(root.string(), "", "cannot create the output folder: " + ec.message());
  }
  dataset::WriteScene(root / "scene.yml", world_.scene);
  SimulationSummary summary;
  summary.subjects = static_cast<int>(subjects_.size());
  for (const char* p : {"non_gesture", "move_to", "point_to"}) summary.frames_per_phase[p] = 0;
  for (const TakeScript& script : Scripts()) {
    const SimulatedTake take = Simulate(script);
    WriteTake(root, take);
    ++summary.takes;
    summary.frames += static_cast<std::int64_t>(take.take.tracks.size());
    if (options_.render)
      summary.rendered_frames += static_cast<std::int64_t>(take.take.tracks.size());
    for (const auto& l : *take.take.labels)
      ++summary.frames_per_phase[std::string(dataset::ToString(l.phase))];
    for (const GestureSpec& g : script.gestures) {
      ++summary.gestures;
      ++(script.session == Session::kCascade ? summary.stage2_gestures : summary.stage1_gestures);
      ++summary.gestures_per_scale[std::string(dataset::ToString(g.scale))];
      ++summary.gestures_per_task[std::string(dataset::ToString(g.task))];
    }
    spdlog::debug("wrote {}/{} ({} frames)", take.take.subject, take.take.name,
                  take.take.tracks.size());
  }
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace pointing::sim
