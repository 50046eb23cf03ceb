#include "common/yaml_fields.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "common/check.h"

namespace pointing {
namespace {

// One member of every type the table supports.
struct AllTypes {
  bool flag = false;
  int count = 0;
  double length_m = 0.0;
  std::uint64_t seed = 0;
  std::string name;
  std::vector<std::string> names;
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();
};

std::span<const YamlField<AllTypes>> FieldsOf(const AllTypes&) {
  using S = AllTypes;
  static const YamlField<S> fields[] = {
      POINTING_YAML_FIELD(S, flag),     POINTING_YAML_FIELD(S, count),
      POINTING_YAML_FIELD(S, length_m), POINTING_YAML_FIELD(S, seed),
      POINTING_YAML_FIELD(S, name),     POINTING_YAML_FIELD(S, names),
      POINTING_YAML_FIELD(S, offset_m)};
  return fields;
}

std::string Write(const AllTypes& s) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  WriteFields(out, s, FieldsOf(s));
  out << YAML::EndMap;
  return out.c_str();
}

AllTypes Read(const std::string& text, const AllTypes& base = {}) {
  AllTypes s = base;
  const YamlReader r("t.yml");
  YamlReader::Handlers handlers;
  AddFieldHandlers(r, s, FieldsOf(s), &handlers);
  r.Map(YAML::Load(text), "", handlers);
  return s;
}

// Property: what the writer emits, the reader reads back exactly, for every member type.
TEST(YamlFields, WrittenValuesReadBackExactly) {
  AllTypes s;
  s.flag = true;
  s.count = -7;
  s.length_m = 0.1 + 0.2;  // not representable in few digits
  s.seed = std::numeric_limits<std::uint64_t>::max();
  s.name = "head_hand";
  s.names = {"a", "b c", ""};
  s.offset_m = {0.17, -0.22, 1e-9};
  const std::string text = Write(s);
  const AllTypes back = Read(text);
  EXPECT_EQ(back.flag, s.flag) << text;
  EXPECT_EQ(back.count, s.count);
  EXPECT_EQ(back.length_m, s.length_m);
  EXPECT_EQ(back.seed, s.seed);
  EXPECT_EQ(back.name, s.name);
  EXPECT_EQ(back.names, s.names);
  EXPECT_EQ(back.offset_m, s.offset_m);
}

TEST(YamlFields, KeysAreTheMemberNamesInTableOrder) {
  const YAML::Node n = YAML::Load(Write(AllTypes{}));
  std::vector<std::string> keys;
  for (const auto& kv : n) keys.push_back(kv.first.Scalar());
  EXPECT_EQ(keys, (std::vector<std::string>{"flag", "count", "length_m", "seed", "name", "names",
                                            "offset_m"}));
}

TEST(YamlFields, AbsentKeysKeepTheBaseAndBadValuesNameTheKey) {
  AllTypes base;
  base.count = 4;
  base.offset_m = {1, 2, 3};
  const AllTypes s = Read("name: x\n", base);
  EXPECT_EQ(s.name, "x");
  EXPECT_EQ(s.count, 4);
  EXPECT_EQ(s.offset_m, base.offset_m);

  const auto where = [](const std::string& text) {
    try {
      Read(text);
    } catch (const FileError& e) {
      return e.where();
    }
    return std::string("no error");
  };
  EXPECT_EQ(where("count: 1.5\n"), "count");
  EXPECT_EQ(where("offset_m: [1, 2]\n"), "offset_m");
  EXPECT_EQ(where("offset_m: [1, two, 3]\n"), "offset_m[1]");
  EXPECT_EQ(where("names: [a, [b]]\n"), "names[1]");
  EXPECT_EQ(where("seed: -1\n"), "seed");
  EXPECT_EQ(where("colour: red\n"), "colour");  // unknown key
}

}  // namespace
}  // namespace pointing
