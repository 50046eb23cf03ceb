#include "pipeline/config.h"

#include <yaml-cpp/yaml.h>

#include <stdexcept>

#include "common/check.h"
#include "common/yaml_reader.h"

namespace pointing::pipeline {

RecognizerOptions LoadRecognizerOptions(const std::filesystem::path& path,
                                        const RecognizerOptions& base,
                                        const ConfigReadOptions& read) {
  return LoadRecognizerOptions(LoadYamlFile(path), base, read);
}

RecognizerOptions LoadRecognizerOptions(const YamlFile& config, const RecognizerOptions& base,
                                        const ConfigReadOptions& read) {
  RecognizerOptions o = base;
  if (config.root.IsNull()) return o;  // an empty file keeps the defaults
  const YamlReader r(config.file);
  using N = const YAML::Node&;
  using K = const std::string&;
  r.Map(config.root, "",
        {{"estimator", [&](N n, K k) { o.estimator = r.Scalar<std::string>(n, k, "a name"); }},
         {"fallback_estimator",
          [&](N n, K k) {
            o.fallback_estimator = n.IsNull() ? "" : r.Scalar<std::string>(n, k, "a name");
          }},
         {"estimators",
          [&](N n, K k) {
            auto& e = o.estimators;
            r.Map(n, k,
                  {{"arm_length_m", [&](N v, K kk) { r.Read(v, kk, &e.arm_length_m); }},
                   {"estimate_shoulder", [&](N v, K kk) { r.Read(v, kk, &e.estimate_shoulder); }},
                   {"shoulder_offset_m",
                    [&](N v, K kk) {
                      r.Read(v, kk, {e.shoulder_offset_m.data(), 3});
                    }},
                   {"min_ray_length_m", [&](N v, K kk) { r.Read(v, kk, &e.min_ray_length_m); }}});
          }},
         {"task",
          [&](N n, K k) {
            auto& t = o.task;
            r.Map(n, k,
                  {{"angular_tolerance_deg",
                    [&](N v, K kk) { r.Read(v, kk, &t.angular_tolerance_deg); }},
                   {"max_object_distance_m",
                    [&](N v, K kk) { r.Read(v, kk, &t.max_object_distance_m); }},
                   {"max_floor_distance_m",
                    [&](N v, K kk) { r.Read(v, kk, &t.max_floor_distance_m); }}});
          }},
         {"events",
          [&](N n, K k) {
            auto& e = o.events;
            r.Map(n, k,
                  {{"stable_s", [&](N v, K kk) { r.Read(v, kk, &e.stable_s); }},
                   {"stable_frames", [&](N v, K kk) { r.Read(v, kk, &e.stable_frames); }},
                   {"cursor_in_move_to", [&](N v, K kk) { r.Read(v, kk, &e.cursor_in_move_to); }},
                   {"decide_after_cursor",
                    [&](N v, K kk) { r.Read(v, kk, &e.decide_after_cursor); }}});
          }},
         // The tracker's section of a shared file: track::LoadBodyTrackerOptions reads it.
         {"tracker", [](N, K) {}}},
        read.allow_other_sections);
  std::string why;
  if (!o.IsValid(&why)) throw FileError(config.file, "", why);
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
  if (config_file.empty()) return ToolRecognizerOptions(nullptr, estimator, base);
  const YamlFile config = LoadYamlFile(config_file);
  return ToolRecognizerOptions(&config, estimator, base);
}

RecognizerOptions ToolRecognizerOptions(const YamlFile* config, const std::string& estimator,
                                        const RecognizerOptions& base) {
  RecognizerOptions options = base;
  if (config) options = LoadRecognizerOptions(*config, base);
  if (!estimator.empty()) options.estimator = estimator;
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  return options;
}

}  // namespace pointing::pipeline
