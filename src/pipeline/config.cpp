#include "pipeline/config.h"

#include <yaml-cpp/yaml.h>

#include <span>
#include <stdexcept>

#include "common/check.h"
#include "common/yaml_fields.h"
#include "common/yaml_reader.h"

namespace pointing::pipeline {

namespace {

// The configurable members of each options struct (common/yaml_fields.h): the loader and
// ToYaml walk the same tables.
std::span<const YamlField<RecognizerOptions>> FieldsOf(const RecognizerOptions&) {
  using S = RecognizerOptions;
  static const YamlField<S> fields[] = {POINTING_YAML_FIELD(S, estimator),
                                        POINTING_YAML_FIELD(S, fallback_estimator),
                                        POINTING_YAML_FIELD(S, min_point_to_arm_deg)};
  return fields;
}

std::span<const YamlField<direction::EstimatorOptions>> FieldsOf(
    const direction::EstimatorOptions&) {
  using S = direction::EstimatorOptions;
  static const YamlField<S> fields[] = {POINTING_YAML_FIELD(S, arm_length_m),
                                        POINTING_YAML_FIELD(S, estimate_shoulder),
                                        POINTING_YAML_FIELD(S, shoulder_offset_m),
                                        POINTING_YAML_FIELD(S, min_ray_length_m),
                                        POINTING_YAML_FIELD(S, small_max_upper_arm_deg),
                                        POINTING_YAML_FIELD(S, small_min_bend_deg),
                                        POINTING_YAML_FIELD(S, small_min_forearm_elevation_deg)};
  return fields;
}

std::span<const YamlField<direction::TaskOptions>> FieldsOf(const direction::TaskOptions&) {
  using S = direction::TaskOptions;
  static const YamlField<S> fields[] = {POINTING_YAML_FIELD(S, angular_tolerance_deg),
                                        POINTING_YAML_FIELD(S, max_object_distance_m),
                                        POINTING_YAML_FIELD(S, max_floor_distance_m)};
  return fields;
}

std::span<const YamlField<EventGeneratorOptions>> FieldsOf(const EventGeneratorOptions&) {
  using S = EventGeneratorOptions;
  static const YamlField<S> fields[] = {
      POINTING_YAML_FIELD(S, stable_s), POINTING_YAML_FIELD(S, stable_frames),
      POINTING_YAML_FIELD(S, cursor_in_move_to), POINTING_YAML_FIELD(S, decide_after_cursor),
      POINTING_YAML_FIELD(S, min_guidance_reach_m)};
  return fields;
}

// Calls visit(name, section) for every nested struct of `o` (RecognizerOptions, const or not),
// in the order of its members.
template <class Options, class Visit>
void ForEachSection(Options& o, Visit&& visit) {
  visit("estimators", o.estimators);
  visit("task", o.task);
  visit("events", o.events);
}

}  // namespace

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
  YamlReader::Handlers handlers;
  AddFieldHandlers(r, o, FieldsOf(o), &handlers);
  ForEachSection(o, [&](const char* name, auto& section) {
    AddSectionHandler(r, name, section, FieldsOf(section), &handlers);
  });
  // The tracker's section of a shared file: track::LoadBodyTrackerOptions reads it.
  handlers["tracker"] = [](const YAML::Node&, const std::string&) {};
  r.Map(config.root, "", handlers, read.allow_other_sections);
  std::string why;
  if (!o.IsValid(&why)) throw FileError(config.file, "", why);
  return o;
}

std::string ToYaml(const RecognizerOptions& o) {
  YAML::Emitter out;
  out.SetDoublePrecision(15);  // 0.17, not 0.17000000000000001
  out << YAML::BeginMap;
  WriteFields(out, o, FieldsOf(o));
  ForEachSection(o, [&](const char* name, const auto& section) {
    WriteSection(out, name, section, FieldsOf(section));
  });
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
