#include "pipeline/config.h"

#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

#include "common/check.h"

namespace pointing::pipeline {

namespace {

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    throw FileError(file_, key, what);
  }

  template <class T>
  T Scalar(const YAML::Node& node, const std::string& key, const char* expected) const {
    if (!node.IsScalar()) Fail(key, std::string("expected ") + expected);
    try {
      return node.as<T>();
    } catch (const YAML::Exception&) {
      Fail(key, std::string("expected ") + expected + ", got '" + node.Scalar() + "'");
    }
  }

  Eigen::Vector3d Vector3(const YAML::Node& node, const std::string& key) const {
    if (!node.IsSequence() || node.size() != 3) Fail(key, "expected a list of 3 numbers");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i)
      v[i] = Scalar<double>(node[i], key + "[" + std::to_string(i) + "]", "a number");
    return v;
  }

  using Handlers =
      std::map<std::string, std::function<void(const YAML::Node&, const std::string&)>>;

  void Map(const YAML::Node& node, const std::string& prefix, const Handlers& handlers,
           bool allow_unknown = false) const {
    if (!node.IsMap()) Fail(prefix.empty() ? "(root)" : prefix, "expected a mapping");
    for (const auto& kv : node) {
      // A mapping or list as a key (`{{}}`) has no string value (found by fuzz_config).
      if (!kv.first.IsScalar())
        Fail(prefix.empty() ? "(root)" : prefix, "expected plain key names, got a complex key");
      const std::string key = kv.first.as<std::string>();
      const std::string full = prefix.empty() ? key : prefix + "." + key;
      const auto it = handlers.find(key);
      if (it == handlers.end()) {
        if (allow_unknown) continue;
        std::string known;
        for (const auto& [k, _] : handlers) known += (known.empty() ? "" : ", ") + k;
        Fail(full, "unknown key (known: " + known + ")");
      }
      it->second(kv.second, full);
    }
  }

 private:
  std::string file_;
};

}  // namespace

RecognizerOptions LoadRecognizerOptions(const std::filesystem::path& path,
                                        const RecognizerOptions& base,
                                        const ConfigReadOptions& read) {
  const std::string file = path.string();
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw FileError(file, "", "cannot read the config file");
  } catch (const YAML::ParserException& e) {
    throw FileError(file, "line " + std::to_string(e.mark.line + 1), "malformed YAML: " + e.msg);
  }
  RecognizerOptions o = base;
  if (root.IsNull()) return o;  // an empty file keeps the defaults
  const Reader r(file);
  using N = const YAML::Node&;
  using K = const std::string&;
  r.Map(
      root, "",
      {{"estimator", [&](N n, K k) { o.estimator = r.Scalar<std::string>(n, k, "a name"); }},
       {"fallback_estimator",
        [&](N n, K k) {
          o.fallback_estimator = n.IsNull() ? "" : r.Scalar<std::string>(n, k, "a name");
        }},
       {"estimators",
        [&](N n, K k) {
          auto& e = o.estimators;
          r.Map(n, k,
                {{"arm_length_m",
                  [&](N v, K kk) { e.arm_length_m = r.Scalar<double>(v, kk, "a number"); }},
                 {"estimate_shoulder",
                  [&](N v, K kk) { e.estimate_shoulder = r.Scalar<bool>(v, kk, "true or false"); }},
                 {"shoulder_offset_m", [&](N v, K kk) { e.shoulder_offset_m = r.Vector3(v, kk); }},
                 {"min_ray_length_m",
                  [&](N v, K kk) { e.min_ray_length_m = r.Scalar<double>(v, kk, "a number"); }}});
        }},
       {"task",
        [&](N n, K k) {
          auto& t = o.task;
          r.Map(
              n, k,
              {{"angular_tolerance_deg",
                [&](N v, K kk) { t.angular_tolerance_deg = r.Scalar<double>(v, kk, "a number"); }},
               {"max_object_distance_m",
                [&](N v, K kk) { t.max_object_distance_m = r.Scalar<double>(v, kk, "a number"); }},
               {"max_floor_distance_m",
                [&](N v, K kk) { t.max_floor_distance_m = r.Scalar<double>(v, kk, "a number"); }}});
        }},
       {"events",
        [&](N n, K k) {
          auto& e = o.events;
          r.Map(n, k,
                {{"stable_s", [&](N v, K kk) { e.stable_s = r.Scalar<double>(v, kk, "a number"); }},
                 {"stable_frames",
                  [&](N v, K kk) { e.stable_frames = r.Scalar<int>(v, kk, "an integer"); }},
                 {"cursor_in_move_to",
                  [&](N v, K kk) { e.cursor_in_move_to = r.Scalar<bool>(v, kk, "true or false"); }},
                 {"decide_after_cursor", [&](N v, K kk) {
                    e.decide_after_cursor = r.Scalar<bool>(v, kk, "true or false");
                  }}});
        }},
       // The tracker's section of a shared file: track::LoadBodyTrackerOptions reads it.
       {"tracker", [](N, K) {}}},
      read.allow_other_sections);
  std::string why;
  if (!o.IsValid(&why)) throw FileError(file, "", why);
  return o;
}

std::string ToYaml(const RecognizerOptions& o) {
  YAML::Emitter out;
  out.SetDoublePrecision(15);  // 0.17, not 0.17000000000000001
  out << YAML::BeginMap;
  out << YAML::Key << "estimator" << YAML::Value << o.estimator;
  out << YAML::Key << "fallback_estimator" << YAML::Value << o.fallback_estimator;
  out << YAML::Key << "estimators" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "arm_length_m" << YAML::Value << o.estimators.arm_length_m;
  out << YAML::Key << "estimate_shoulder" << YAML::Value << o.estimators.estimate_shoulder;
  out << YAML::Key << "shoulder_offset_m" << YAML::Value << YAML::Flow << YAML::BeginSeq
      << o.estimators.shoulder_offset_m.x() << o.estimators.shoulder_offset_m.y()
      << o.estimators.shoulder_offset_m.z() << YAML::EndSeq;
  out << YAML::Key << "min_ray_length_m" << YAML::Value << o.estimators.min_ray_length_m;
  out << YAML::EndMap;
  out << YAML::Key << "task" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "angular_tolerance_deg" << YAML::Value << o.task.angular_tolerance_deg;
  out << YAML::Key << "max_object_distance_m" << YAML::Value << o.task.max_object_distance_m;
  out << YAML::Key << "max_floor_distance_m" << YAML::Value << o.task.max_floor_distance_m;
  out << YAML::EndMap;
  out << YAML::Key << "events" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "stable_s" << YAML::Value << o.events.stable_s;
  out << YAML::Key << "stable_frames" << YAML::Value << o.events.stable_frames;
  out << YAML::Key << "cursor_in_move_to" << YAML::Value << o.events.cursor_in_move_to;
  out << YAML::Key << "decide_after_cursor" << YAML::Value << o.events.decide_after_cursor;
  out << YAML::EndMap;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

RecognizerOptions ToolRecognizerOptions(const std::string& config_file,
                                        const std::string& estimator,
                                        const RecognizerOptions& base) {
  RecognizerOptions options = base;
  if (!config_file.empty()) options = LoadRecognizerOptions(config_file, base);
  if (!estimator.empty()) options.estimator = estimator;
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  return options;
}

}  // namespace pointing::pipeline
