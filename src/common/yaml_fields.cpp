#include "common/yaml_fields.h"

namespace pointing {

void WriteYamlValue(YAML::Emitter& out, bool v) { out << v; }
void WriteYamlValue(YAML::Emitter& out, int v) { out << v; }
void WriteYamlValue(YAML::Emitter& out, double v) { out << v; }
void WriteYamlValue(YAML::Emitter& out, std::uint64_t v) { out << v; }
void WriteYamlValue(YAML::Emitter& out, const std::string& v) { out << v; }

void WriteYamlValue(YAML::Emitter& out, const std::vector<std::string>& v) {
  out << YAML::Flow << YAML::BeginSeq;
  for (const auto& s : v) out << s;
  out << YAML::EndSeq;
}

void WriteYamlValue(YAML::Emitter& out, const Eigen::Vector3d& v) {
  out << YAML::Flow << YAML::BeginSeq << v.x() << v.y() << v.z() << YAML::EndSeq;
}

}  // namespace pointing
