// Reading YAML files into options structs, with errors that name the file and the dotted key
// (pointing::FileError). Shared by the recognizer's and the tracker's loaders (pipeline/config.h,
// track/config.h), scene.yml and meta.yml (dataset/io.h), the model files (hmm/model_io.h) and the
// ROS camera_info reader (capture/calibration.h), so all of them word their errors the same way:
//
//   cfg.yml: line 3, column 9: malformed YAML: ...
//   cfg.yml: tracker.torso.band_heigth_m: unknown key (known: band_half_width_ratio, ...)
//   cfg.yml: events.stable_frames: expected an integer, got 'three'
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace pointing {

/// A parsed YAML file and its name, so that one parse can feed several loaders.
struct YamlFile {
  std::string file;  ///< as given; every FileError names it
  YAML::Node root;   ///< null for an empty file
};

/// Parses `path`. Throws FileError: ReadTextFile's "file not found" / "cannot read the file: ..."
/// (a folder, no permission; common/atomic_file.h) or "line L, column C: malformed YAML: ..." (a
/// syntax error).
YamlFile LoadYamlFile(const std::filesystem::path& path);

/// Typed reads from the nodes of one file. Keys are dotted paths ("task.angular_tolerance_deg",
/// "estimators.shoulder_offset_m[2]"); the root mapping is "(root)".
class YamlReader {
 public:
  /// Called with a key's node and its full dotted name.
  using Handler = std::function<void(const YAML::Node&, const std::string&)>;
  using Handlers = std::map<std::string, Handler>;

  explicit YamlReader(std::string file) : file_(std::move(file)) {}

  const std::string& file() const { return file_; }

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;

  /// "a mapping", "a list", "nothing", "nothing (the key is missing)" (an undefined node, e.g.
  /// map["absent"]) or the scalar in quotes: what an error says it got.
  static std::string Describe(const YAML::Node& node);

  /// Reads a scalar as T (bool, int, double, std::uint64_t, std::string), or fails with
  /// "expected <expected>, got <Describe(node)>".
  template <class T>
  T Scalar(const YAML::Node& node, const std::string& key, const char* expected) const {
    // IsDefined first: the type tests throw YAML::InvalidNode on a missing key's node.
    if (node.IsDefined() && node.IsScalar()) {
      try {
        return node.as<T>();
      } catch (const YAML::Exception&) {
      }
    }
    Fail(key, std::string("expected ") + expected + ", got " + Describe(node));
  }

  // One overload per option type; the wording of `expected` is the same for every file.
  void Read(const YAML::Node& node, const std::string& key, bool* value) const;
  void Read(const YAML::Node& node, const std::string& key, int* value) const;
  void Read(const YAML::Node& node, const std::string& key, double* value) const;
  void Read(const YAML::Node& node, const std::string& key, std::uint64_t* value) const;
  /// A null node (`key:` with nothing after it) reads as "".
  void Read(const YAML::Node& node, const std::string& key, std::string* value) const;
  void Read(const YAML::Node& node, const std::string& key, std::vector<std::string>* value) const;
  /// A number that must be finite (no .inf / .nan): "expected a finite number" otherwise. The
  /// plain double overload above accepts them, as options may.
  double Finite(const YAML::Node& node, const std::string& key) const;
  /// A list of exactly values.size() numbers (a fixed-size vector: a point, a normal).
  void Read(const YAML::Node& node, const std::string& key, std::span<double> values) const;
  /// The same, each number finite ("key[i]: expected a finite number" otherwise).
  void Finite(const YAML::Node& node, const std::string& key, std::span<double> values) const;

  /// Walks mapping `node` (named `prefix`, "" for the root): each key goes to its handler; a key
  /// without one fails with "unknown key (known: ...)" unless `allow_unknown`. Keys must be plain
  /// scalars (a mapping used as a key fails; found by fuzz_config).
  void Map(const YAML::Node& node, const std::string& prefix, const Handlers& handlers,
           bool allow_unknown = false) const;

 private:
  std::string file_;
};

}  // namespace pointing
