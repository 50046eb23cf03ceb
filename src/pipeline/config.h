// YAML configuration onto RecognizerOptions (the same structs, so each default lives in one
// place). Keys, all optional (docs/events.md lists them with their defaults):
//
//   estimator: hmm                  # direction/estimators.h names
//   fallback_estimator: head_hand   # "" = none
//   estimators: {arm_length_m, estimate_shoulder, shoulder_offset_m: [x, y, z], min_ray_length_m}
//   task: {angular_tolerance_deg, max_object_distance_m, max_floor_distance_m}
//   events: {stable_s, stable_frames, cursor_in_move_to, decide_after_cursor}
//   tracker: {...}                  # skipped here: the tracker's section (track/config.h), so
//                                   # one file configures both (pointing-robot --config)
#pragma once

#include <filesystem>
#include <string>

#include "pipeline/recognizer.h"

namespace pointing {
struct YamlFile;  // common/yaml_reader.h
}

namespace pointing::pipeline {

struct ConfigReadOptions {
  /// Ignore top-level keys this loader does not know (other modules' sections of a shared
  /// config file); nested unknown keys are always an error.
  bool allow_other_sections = false;
};

/// Reads `path` over the defaults of `base`.
/// @throws pointing::FileError naming the file and the key for an unreadable file, an unknown
/// key, a value of the wrong type, or options that fail IsValid.
RecognizerOptions LoadRecognizerOptions(const std::filesystem::path& path,
                                        const RecognizerOptions& base = {},
                                        const ConfigReadOptions& read = {});

/// The same from a file already parsed (LoadYamlFile), e.g. one shared with the tracker's
/// loader (track/config.h).
RecognizerOptions LoadRecognizerOptions(const YamlFile& config, const RecognizerOptions& base = {},
                                        const ConfigReadOptions& read = {});

/// What a tool runs with: `config_file` read over the tool's defaults `base` (none if empty),
/// then `estimator` over that (kept if empty): the tools' --config and --estimator.
/// @throws pointing::FileError for a bad file, std::invalid_argument for options that fail
/// IsValid (e.g. an unknown estimator).
RecognizerOptions ToolRecognizerOptions(const std::string& config_file,
                                        const std::string& estimator,
                                        const RecognizerOptions& base = {});

/// The same from a file already parsed (nullptr: no file).
RecognizerOptions ToolRecognizerOptions(const YamlFile* config, const std::string& estimator,
                                        const RecognizerOptions& base = {});

/// The options as YAML in the layout above (what `--print-config` shows).
std::string ToYaml(const RecognizerOptions& options);

}  // namespace pointing::pipeline
