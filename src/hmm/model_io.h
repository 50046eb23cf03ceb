// Model files (YAML, read and written with yaml-cpp; docs/models.md documents every field).
//
// Every loader validates what it reads and throws pointing::FileError naming the file and the key
// (e.g. `classes.move_to.transition[1]`) for a wrong format_version, a missing key, a wrong shape,
// a probability row that does not sum to 1 or a covariance that is not positive definite.
#pragma once

#include <filesystem>
#include <optional>
#include <string_view>

#include "hmm/hemisphere.h"
#include "hmm/hmm.h"
#include "hmm/spotting.h"

namespace pointing::hmm {

/// The format_version every file here carries; loaders accept exactly this version.
inline constexpr int kModelFormatVersion = 1;

/// File names of a models directory (what pointing-train writes and the cascade loads).
inline constexpr const char* kHemisphereFile = "hemisphere.yml";
inline constexpr const char* kSpottingFile = "spotting.yml";

/// The names of the spotting options' choices, as spotting.yml and pointing-train spell them:
/// "state_mean" / "posterior" and "window" / "network".
const char* SpottingInputName(SpottingInput input);
const char* SpottingDecisionName(SpottingDecision decision);
/// The choice a name above stands for; nullopt for any other string.
std::optional<SpottingInput> ParseSpottingInput(std::string_view name);
std::optional<SpottingDecision> ParseSpottingDecision(std::string_view name);

/// A general HMM (kind: hmm).
void SaveHmm(const std::filesystem::path& path, const Hmm& model);
Hmm LoadHmm(const std::filesystem::path& path);

/// Stage 1 (kind: hemisphere_hmm): options and the 101 state mixtures; A and pi follow from the
/// options (hemisphere.h) and are rebuilt on load.
void SaveHemisphereModel(const std::filesystem::path& path, const HemisphereModel& model);
HemisphereModel LoadHemisphereModel(const std::filesystem::path& path);

/// Stage 2 (kind: spotting_hmms): window options and the three class HMMs.
void SaveSpottingModel(const std::filesystem::path& path, const SpottingModel& model);
SpottingModel LoadSpottingModel(const std::filesystem::path& path);

}  // namespace pointing::hmm
