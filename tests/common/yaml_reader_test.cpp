#include "common/yaml_reader.h"

#include <gtest/gtest.h>

#include <array>
#include <string>
#include <vector>

#include "common/check.h"
#include "support/scratch_dir.h"

namespace pointing {
namespace {

// The FileError of `f`, or a test failure.
template <class F>
FileError ErrorOf(F f) {
  try {
    f();
  } catch (const FileError& e) {
    return e;
  }
  ADD_FAILURE() << "no FileError";
  return FileError("", "", "");
}

TEST(LoadYamlFile, NamesTheFileAndTheLineOfASyntaxError) {
  const testing::ScratchDir dir;
  const auto good = dir.Write("good.yml", "a: 1\n");
  EXPECT_EQ(LoadYamlFile(good).file, good.string());
  EXPECT_EQ(LoadYamlFile(good).root["a"].as<int>(), 1);
  EXPECT_TRUE(LoadYamlFile(dir.Write("empty.yml", "")).root.IsNull());

  const auto bad = dir.Write("bad.yml", "a: 1\nb: [1, 2\n");
  const FileError e = ErrorOf([&] { LoadYamlFile(bad); });
  EXPECT_EQ(e.file(), bad.string());
  // yaml-cpp reports the unclosed list at the end of the input.
  EXPECT_EQ(e.where().rfind("line 3, column ", 0), 0u) << e.where();
  EXPECT_NE(std::string(e.what()).find("malformed YAML"), std::string::npos) << e.what();

  const FileError missing = ErrorOf([&] { LoadYamlFile(dir / "none.yml"); });
  EXPECT_EQ(missing.file(), (dir / "none.yml").string());
  EXPECT_NE(std::string(missing.what()).find("file not found"), std::string::npos);
  const FileError folder = ErrorOf([&] { LoadYamlFile(dir.path()); });
  EXPECT_NE(std::string(folder.what()).find("cannot read the file"), std::string::npos)
      << folder.what();
}

TEST(YamlReader, ReadsEachTypeAndSaysWhatItGotOtherwise) {
  const YamlReader r("cfg.yml");
  const YAML::Node n = YAML::Load(
      "b: true\ni: -3\nd: 2.5\nu: 18446744073709551615\ns: text\nnull_s:\nl: [x, y]\n"
      "v: [1, 2, 3]\nm: {k: 1}\n");
  bool b = false;
  int i = 0;
  double d = 0;
  std::uint64_t u = 0;
  std::string s = "old", null_s = "old";
  std::vector<std::string> l;
  std::array<double, 3> v{};
  r.Read(n["b"], "b", &b);
  r.Read(n["i"], "i", &i);
  r.Read(n["d"], "d", &d);
  r.Read(n["u"], "u", &u);
  r.Read(n["s"], "s", &s);
  r.Read(n["null_s"], "null_s", &null_s);
  r.Read(n["l"], "l", &l);
  r.Read(n["v"], "v", v);
  EXPECT_TRUE(b);
  EXPECT_EQ(i, -3);
  EXPECT_DOUBLE_EQ(d, 2.5);
  EXPECT_EQ(u, 18446744073709551615ull);
  EXPECT_EQ(s, "text");
  EXPECT_EQ(null_s, "");
  EXPECT_EQ(l, (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(v, (std::array<double, 3>{1, 2, 3}));

  const auto message = [&](auto f) { return std::string(ErrorOf(f).what()); };
  EXPECT_EQ(message([&] { r.Read(n["s"], "s", &i); }),
            "cfg.yml: s: expected an integer, got 'text'");
  EXPECT_EQ(message([&] { r.Read(n["m"], "m", &d); }),
            "cfg.yml: m: expected a number, got a mapping");
  EXPECT_EQ(message([&] { r.Read(n["i"], "i", &u); }),
            "cfg.yml: i: expected a non-negative integer, got '-3'");
  EXPECT_EQ(message([&] { r.Read(n["d"], "d", &b); }),
            "cfg.yml: d: expected true or false, got '2.5'");
  EXPECT_EQ(message([&] { r.Read(n["l"], "l", &s); }), "cfg.yml: l: expected a string, got a list");
  EXPECT_EQ(message([&] { r.Read(n["s"], "s", &l); }),
            "cfg.yml: s: expected a list of strings, got 'text'");
  // A missing key's node (yaml-cpp's "zombie") throws YAML::InvalidNode on any type test.
  EXPECT_EQ(message([&] { r.Read(n["absent"], "absent", &d); }),
            "cfg.yml: absent: expected a number, got nothing (the key is missing)");
  EXPECT_EQ(message([&] { r.Read(n["absent"], "absent", &s); }),
            "cfg.yml: absent: expected a string, got nothing (the key is missing)");
  EXPECT_EQ(message([&] { r.Read(n["absent"], "absent", &l); }),
            "cfg.yml: absent: expected a list of strings, got nothing (the key is missing)");
  EXPECT_EQ(message([&] { r.Read(n["absent"], "absent", std::span<double>(v)); }),
            "cfg.yml: absent: expected a list of 3 numbers, got nothing (the key is missing)");
  EXPECT_EQ(message([&] { r.Map(n["absent"], "absent", {}); }),
            "cfg.yml: absent: expected a mapping, got nothing (the key is missing)");
  std::array<double, 2> two{};
  EXPECT_EQ(message([&] { r.Read(n["v"], "v", two); }),
            "cfg.yml: v: expected a list of 2 numbers, got a list");
  EXPECT_EQ(message([&] { r.Read(n["l"], "p", std::span<double>(v)); }),
            "cfg.yml: p: expected a list of 3 numbers, got a list");
}

TEST(YamlReader, FiniteRefusesInfinityAndNan) {
  const YamlReader r("cfg.yml");
  EXPECT_DOUBLE_EQ(r.Finite(YAML::Load("2.5"), "x"), 2.5);
  for (const char* text : {".inf", "-.inf", ".nan"}) {
    const FileError e = ErrorOf([&] { r.Finite(YAML::Load(text), "x"); });
    EXPECT_EQ(e.where(), "x") << text;
    EXPECT_NE(std::string(e.what()).find("expected a finite number"), std::string::npos) << text;
  }
  EXPECT_EQ(ErrorOf([&] { r.Finite(YAML::Load("abc"), "x"); }).where(), "x");
}

TEST(YamlReader, AFiniteListNamesTheElementThatIsNot) {
  const YamlReader r("cfg.yml");
  std::array<double, 3> v{};
  r.Finite(YAML::Load("[1, 2.5, -3]"), "p", v);
  EXPECT_EQ(v, (std::array<double, 3>{1, 2.5, -3}));
  const FileError inf = ErrorOf([&] { r.Finite(YAML::Load("[1, .inf, 3]"), "p", v); });
  EXPECT_EQ(inf.where(), "p[1]");
  EXPECT_NE(std::string(inf.what()).find("expected a finite number"), std::string::npos);
  EXPECT_EQ(ErrorOf([&] { r.Finite(YAML::Load("[1, 2, .nan]"), "p", v); }).where(), "p[2]");
  const FileError shorter = ErrorOf([&] { r.Finite(YAML::Load("[1, 2]"), "p", v); });
  EXPECT_EQ(shorter.where(), "p");
  EXPECT_NE(std::string(shorter.what()).find("expected a list of 3 numbers, got a list"),
            std::string::npos);
}

TEST(YamlReader, ANumberInAListIsNamedByItsIndex) {
  const YamlReader r("cfg.yml");
  std::array<double, 3> v{};
  const FileError e = ErrorOf([&] { r.Read(YAML::Load("[1, x, 3]"), "a.p", v); });
  EXPECT_EQ(e.where(), "a.p[1]");
}

TEST(YamlReader, MapNamesUnknownKeysWithTheKnownOnes) {
  const YamlReader r("cfg.yml");
  int a = 0, b = 0;
  const YamlReader::Handlers handlers = {
      {"a", [&](const YAML::Node& n, const std::string& k) { r.Read(n, k, &a); }},
      {"b", [&](const YAML::Node& n, const std::string& k) { r.Read(n, k, &b); }}};
  r.Map(YAML::Load("{a: 1, b: 2}"), "sec", handlers);
  EXPECT_EQ(a, 1);
  EXPECT_EQ(b, 2);

  const FileError unknown = ErrorOf([&] { r.Map(YAML::Load("{a: 1, c: 2}"), "sec", handlers); });
  EXPECT_EQ(unknown.where(), "sec.c");
  EXPECT_NE(std::string(unknown.what()).find("unknown key (known: a, b)"), std::string::npos);
  EXPECT_NO_THROW(r.Map(YAML::Load("{a: 5, c: 2}"), "sec", handlers, /*allow_unknown=*/true));
  EXPECT_EQ(a, 5);

  EXPECT_EQ(ErrorOf([&] { r.Map(YAML::Load("{b: x}"), "", handlers); }).where(), "b");
  EXPECT_EQ(ErrorOf([&] { r.Map(YAML::Load("[1]"), "", handlers); }).where(), "(root)");
  const FileError not_map = ErrorOf([&] { r.Map(YAML::Load("3"), "sec", handlers); });
  EXPECT_EQ(not_map.where(), "sec");
  EXPECT_NE(std::string(not_map.what()).find("expected a mapping, got '3'"), std::string::npos);
}

TEST(YamlReader, AComplexKeyIsAFileError) {
  // fuzz_config, 2026-12-13: a mapping used as a key has no string value.
  const YamlReader r("cfg.yml");
  const FileError e = ErrorOf([&] { r.Map(YAML::Load("{{}}"), "", {}); });
  EXPECT_EQ(e.where(), "(root)");
  EXPECT_NE(std::string(e.what()).find("complex key"), std::string::npos);
}

}  // namespace
}  // namespace pointing
