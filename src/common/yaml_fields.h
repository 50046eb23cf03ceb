// An options struct's configurable members as one table that serves both directions: the loader
// (YAML -> struct, through YamlReader, so errors name the file and the dotted key) and the writer
// (struct -> YAML, the tools' --print-config). A member added to the table is read and written;
// the two cannot drift apart. Used by the recognizer's and the tracker's config loaders
// (pipeline/config.cpp, track/config.cpp):
//
//   std::span<const YamlField<TaskOptions>> FieldsOf(const TaskOptions&) {
//     static const YamlField<TaskOptions> fields[] = {
//         POINTING_YAML_FIELD(TaskOptions, angular_tolerance_deg), ...};
//     return fields;
//   }
//   AddFieldHandlers(reader, options, FieldsOf(options), &handlers);  // top-level keys
//   AddSectionHandler(reader, "task", options.task, FieldsOf(options.task), &handlers);
//   reader.Map(root, "", handlers);
//   WriteFields(emitter, options, FieldsOf(options));
//   WriteSection(emitter, "task", options.task, FieldsOf(options.task));
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "common/yaml_reader.h"

namespace pointing {

/// One configurable member of struct S: its key (the member's name) and the member.
template <class S>
struct YamlField {
  const char* name;
  std::variant<bool S::*, int S::*, double S::*, std::uint64_t S::*, std::string S::*,
               std::vector<std::string> S::*, Eigen::Vector3d S::*>
      member;
};

/// The table entry of member `m` of struct `S`, keyed by the member's name.
#define POINTING_YAML_FIELD(S, m) \
  ::pointing::YamlField<S> { #m, &S::m }

/// An option's value from its node: YamlReader's overloads, and a list of 3 numbers for an
/// Eigen::Vector3d.
template <class T>
void ReadYamlValue(const YamlReader& r, const YAML::Node& n, const std::string& key, T* v) {
  r.Read(n, key, v);
}
inline void ReadYamlValue(const YamlReader& r, const YAML::Node& n, const std::string& key,
                          Eigen::Vector3d* v) {
  r.Read(n, key, std::span<double>(v->data(), 3));
}

/// An option's value as YAML (lists in flow style: `[0.2, 0.25, 0.1]`).
void WriteYamlValue(YAML::Emitter& out, bool v);
void WriteYamlValue(YAML::Emitter& out, int v);
void WriteYamlValue(YAML::Emitter& out, double v);
void WriteYamlValue(YAML::Emitter& out, std::uint64_t v);
void WriteYamlValue(YAML::Emitter& out, const std::string& v);
void WriteYamlValue(YAML::Emitter& out, const std::vector<std::string>& v);
void WriteYamlValue(YAML::Emitter& out, const Eigen::Vector3d& v);

/// Adds to `handlers` one handler per field, which reads its node into `s`'s member. `r` and `s`
/// must outlive the handlers.
template <class S>
void AddFieldHandlers(const YamlReader& r, S& s, std::span<const YamlField<S>> fields,
                      YamlReader::Handlers* handlers) {
  for (const YamlField<S>& f : fields) {
    (*handlers)[f.name] = [&r, &s, member = f.member](const YAML::Node& n, const std::string& key) {
      std::visit([&](auto m) { ReadYamlValue(r, n, key, &(s.*m)); }, member);
    };
  }
}

/// Adds to `handlers` the handler of section `name`: a mapping whose keys are `fields` of
/// `section` (nested options struct); any other key there is "unknown key (known: ...)".
template <class S>
void AddSectionHandler(const YamlReader& r, const char* name, S& section,
                       std::span<const YamlField<S>> fields, YamlReader::Handlers* handlers) {
  (*handlers)[name] = [&r, &section, fields](const YAML::Node& n, const std::string& key) {
    YamlReader::Handlers inner;
    AddFieldHandlers(r, section, fields, &inner);
    r.Map(n, key, inner);
  };
}

/// Writes every field as a key and its value, in the table's order, into the open mapping.
template <class S>
void WriteFields(YAML::Emitter& out, const S& s, std::span<const YamlField<S>> fields) {
  for (const YamlField<S>& f : fields) {
    out << YAML::Key << f.name << YAML::Value;
    std::visit([&](auto m) { WriteYamlValue(out, s.*m); }, f.member);
  }
}

/// Writes section `name`: a key and the mapping of `section`'s fields.
template <class S>
void WriteSection(YAML::Emitter& out, const char* name, const S& section,
                  std::span<const YamlField<S>> fields) {
  out << YAML::Key << name << YAML::Value << YAML::BeginMap;
  WriteFields(out, section, fields);
  out << YAML::EndMap;
}

}  // namespace pointing
