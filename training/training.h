// Turning recorded takes (the recording format) into training samples for the cascade, training
// both stages, and running a trained cascade over a take. pointing-train uses it, and so can
// pointing-eval (issue 7): the same code builds the samples for every fold.
#pragma once

#include <array>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dataset/types.h"
#include "hmm/cascade.h"
#include "hmm/hemisphere.h"
#include "hmm/spotting.h"

namespace pointing::training {

struct TrainOptions {
  hmm::HemisphereOptions hemisphere;
  hmm::SpottingOptions spotting;
  /// Body-estimation defaults; the floor of each take's scene is filled in per take.
  hmm::BodyOptions body;
  /// Use meta.yml height_m / handedness as known facts (off: a robot does not know them).
  bool use_meta_height = false;
  bool use_meta_handedness = false;
  /// Stage-2 training windows: true = only windows whose frames all carry the same phase (the
  /// paper's isolated segments); false = every window, labelled by its last frame.
  bool whole_windows_only = true;
  /// Set the spotting log prior to log(share of labelled frames per phase) of the training takes
  /// (a MAP decision); false keeps options.spotting.log_prior (zero: the paper's ML decision).
  bool class_prior_from_data = true;
  /// Set the network decision's segment lengths and class switches (SpottingOptions::network)
  /// from the training labels.
  bool network_from_data = true;
  /// At most this many stage-2 windows per class (an even stride over all of them) keep
  /// Baum-Welch fast on big corpora; 0 = no limit.
  int max_windows_per_class = 2000;
  /// Subjects to use (empty = all) and to leave out.
  std::vector<std::string> subjects;
  std::vector<std::string> exclude_subjects;
};

struct Models {
  std::shared_ptr<const hmm::HemisphereModel> hemisphere;
  std::shared_ptr<const hmm::SpottingModel> spotting;
};

struct TrainingSummary {
  int takes_used = 0;
  std::vector<std::string> skipped;  ///< "subject/take: reason"
  std::vector<std::string> subjects;
  std::map<std::string, int> gestures_per_phase;  ///< labelled segments per phase name
  std::map<std::string, int> gestures_per_scale;  ///< point_to segments per scale name
  int hemisphere_samples = 0;
  /// A training row had a shoulder column (HemisphereModel::shoulder_columns of the models).
  bool shoulder_columns = false;
  hmm::HemisphereTrainingSummary hemisphere;
  hmm::SpottingTrainingSummary spotting;
  double seconds = 0.0;
  /// Multi-line human-readable report (what pointing-train prints).
  std::string Report() const;
};

/// "k0,k1,k2" (Gaussians per state of non_gesture, move_to, point_to; 0 = SpottingOptions::
/// components), as for SpottingOptions::class_components; nullopt unless three integers >= 0.
std::optional<std::array<int, hmm::kPhaseCount>> ParseClassComponents(const std::string& text);

/// The stage-2 feature set of `o`: paper (6), observed_hand (9), observed_velocity (12),
/// observed_speed (13, the seventh session's default) or observed_lookahead (16: the default
/// since the ninth session); observed_extension is separate.
std::string FeatureSetName(const hmm::SpottingOptions& o);
/// Sets observed_hand, observed_velocity, observed_speed and observed_lookahead from a
/// FeatureSetName; false (o untouched) for any other name.
bool SetFeatureSet(const std::string& name, hmm::SpottingOptions* o);

/// dataset enums as hmm enums (a tracks.csv row as an hmm::BodyFrame: pipeline::ToBodyFrame).
hmm::Phase ToPhase(dataset::Phase phase);
hmm::Hand ToHand(dataset::Hand hand);

/// Body options for one take: options.body plus the scene's floor (pipeline::BodyOptionsFor) and
/// meta facts when asked.
hmm::BodyOptions BodyOptionsFor(const dataset::Dataset& data, const dataset::Take& take,
                                const TrainOptions& options);

/// Takes selected by options.subjects / exclude_subjects, labelled ones only; unlabelled takes go
/// to `skipped` with a reason.
/// @throws std::invalid_argument for a name in either list that is no subject of `data`.
std::vector<const dataset::Take*> SelectTakes(const dataset::Dataset& data,
                                              const TrainOptions& options,
                                              std::vector<std::string>* skipped);

/// Stage-1 samples of one take: every labelled point_to frame whose hand and target are known,
/// its state = the grid state nearest to where the head->target line leaves the shoulder sphere
/// of options.direction_radius arm lengths (1: the hemisphere).
std::vector<hmm::HemisphereSample> HemisphereSamples(const dataset::Take& take,
                                                     const hmm::BodyOptions& body,
                                                     const hmm::HemisphereOptions& options);

/// Stage-2 windows of one take: the take is run through a stage-1-only cascade and every labelled
/// frame with a full window adds that window to the class of its label.
void SpottingWindows(const dataset::Take& take, const hmm::BodyOptions& body,
                     const std::shared_ptr<const hmm::HemisphereModel>& stage1,
                     const hmm::SpottingOptions& options,
                     std::array<std::vector<hmm::Sequence>, hmm::kPhaseCount>* windows,
                     bool whole_windows_only = true);

/// Trains stage 1, then stage 2 on stage-1 outputs, from the selected takes. `progress` (may be
/// empty) is called with (done, total) work units.
/// @throws std::invalid_argument if no labelled take is selected or a class has no window.
Models Train(const dataset::Dataset& data, const TrainOptions& options, TrainingSummary* summary,
             const std::function<void(int, int)>& progress = {});

/// models_dir/hemisphere.yml and models_dir/spotting.yml.
void SaveModels(const std::filesystem::path& models_dir, const Models& models);
/// @throws FileError naming the file and key.
Models LoadModels(const std::filesystem::path& models_dir);

/// Runs a fresh cascade over every row of a take; `run` gives the run-time options (its
/// body options are replaced by BodyOptionsFor the take).
std::vector<hmm::CascadeOutput> RunCascade(const dataset::Dataset& data, const dataset::Take& take,
                                           const Models& models, const TrainOptions& options = {},
                                           const hmm::CascadeOptions& run = {});

}  // namespace pointing::training
