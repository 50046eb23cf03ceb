#include "common/yaml_reader.h"

#include <cmath>

#include "common/atomic_file.h"
#include "common/check.h"

namespace pointing {

YamlFile LoadYamlFile(const std::filesystem::path& path) {
  YamlFile f{path.string(), {}};
  const std::string text = ReadTextFile(path);
  try {
    f.root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw FileError(
        f.file,
        "line " + std::to_string(e.mark.line + 1) + ", column " + std::to_string(e.mark.column + 1),
        "malformed YAML: " + e.msg);
  }
  return f;
}

void YamlReader::Fail(const std::string& key, const std::string& what) const {
  throw FileError(file_, key, what);
}

std::string YamlReader::Describe(const YAML::Node& node) {
  if (!node.IsDefined()) return "nothing (the key is missing)";
  if (node.IsMap()) return "a mapping";
  if (node.IsSequence()) return "a list";
  if (node.IsNull()) return "nothing";
  return "'" + node.Scalar() + "'";
}

void YamlReader::Read(const YAML::Node& node, const std::string& key, bool* value) const {
  *value = Scalar<bool>(node, key, "true or false");
}

void YamlReader::Read(const YAML::Node& node, const std::string& key, int* value) const {
  *value = Scalar<int>(node, key, "an integer");
}

void YamlReader::Read(const YAML::Node& node, const std::string& key, double* value) const {
  *value = Scalar<double>(node, key, "a number");
}

double YamlReader::Finite(const YAML::Node& node, const std::string& key) const {
  double v = 0;
  Read(node, key, &v);
  if (!std::isfinite(v)) Fail(key, "expected a finite number");
  return v;
}

void YamlReader::Read(const YAML::Node& node, const std::string& key, std::uint64_t* value) const {
  *value = Scalar<std::uint64_t>(node, key, "a non-negative integer");
}

void YamlReader::Read(const YAML::Node& node, const std::string& key, std::string* value) const {
  *value = node.IsDefined() && node.IsNull() ? "" : Scalar<std::string>(node, key, "a string");
}

void YamlReader::Read(const YAML::Node& node, const std::string& key,
                      std::vector<std::string>* value) const {
  if (!node.IsDefined() || !node.IsSequence())
    Fail(key, "expected a list of strings, got " + Describe(node));
  value->clear();
  for (std::size_t i = 0; i < node.size(); ++i)
    value->push_back(Scalar<std::string>(node[i], key + "[" + std::to_string(i) + "]", "a string"));
}

namespace {
void CheckListOf(const YamlReader& r, const YAML::Node& node, const std::string& key,
                 std::size_t n) {
  if (!node.IsDefined() || !node.IsSequence() || node.size() != n)
    r.Fail(key, "expected a list of " + std::to_string(n) + " numbers, got " +
                    YamlReader::Describe(node));
}
std::string Element(const std::string& key, std::size_t i) {
  return key + "[" + std::to_string(i) + "]";
}
}  // namespace

void YamlReader::Read(const YAML::Node& node, const std::string& key,
                      std::span<double> values) const {
  CheckListOf(*this, node, key, values.size());
  for (std::size_t i = 0; i < values.size(); ++i)
    values[i] = Scalar<double>(node[i], Element(key, i), "a number");
}

void YamlReader::Finite(const YAML::Node& node, const std::string& key,
                        std::span<double> values) const {
  CheckListOf(*this, node, key, values.size());
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = Finite(node[i], Element(key, i));
}

void YamlReader::Map(const YAML::Node& node, const std::string& prefix, const Handlers& handlers,
                     bool allow_unknown) const {
  const std::string where = prefix.empty() ? "(root)" : prefix;
  if (!node.IsDefined() || !node.IsMap()) Fail(where, "expected a mapping, got " + Describe(node));
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) Fail(where, "expected plain key names, got a complex key");
    const std::string key = kv.first.Scalar();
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

}  // namespace pointing
