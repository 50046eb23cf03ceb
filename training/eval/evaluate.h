// Running the system over labelled takes and scoring it: leave-one-subject-out cross-validation
// (train on every other subject, test on the one left out) or scoring given models.
//
// Per frame the runner does what the onboard process does: the cascade (src/hmm) turns the
// tracked parts into the pointing hand, the mapped hands and the phase; the estimators of
// src/direction turn them into rays; ResolveTask (src/direction) resolves the default ray against
// the take's scene. The records (metrics.h) keep what the metrics need.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dataset/types.h"
#include "direction/estimators.h"
#include "direction/task.h"
#include "eval/metrics.h"
#include "training/training.h"

namespace pointing::eval {

/// The two models of a models directory: the training library's (training/training.h), loaded
/// with training::LoadModels (throws FileError naming the file and key).
using Models = training::Models;

struct EvalOptions {
  /// Estimator reported as `default` and used for target selection, cursor and guidance
  /// (a kEstimators name). Chosen from our own figures (docs/results.md).
  std::string default_estimator = "hmm_posterior";
  /// Diagnostic: the non-HMM estimators use the labelled hand instead of the cascade's choice
  /// (separates hand-choice errors from direction errors; the HMM rays keep the cascade's hand).
  bool oracle_hand = false;
  /// Folds trained and tested at once (one thread each); this machine has 2 cores.
  int threads = 2;
  /// Bin width of the per-direction table (paper Fig. 15 uses 10 deg test markers), degrees.
  double bin_deg = 10.0;
  /// Training options of every fold (what pointing-train uses by default) and, through
  /// training::BodyOptionsFor, the body options the test takes are run with: the same floor and
  /// meta.yml rules in training and testing.
  training::TrainOptions training;
  /// The cascade's run-time options on the test takes (decision_lag_s, reset_after_s, ...); its
  /// body options come from `training` per take.
  hmm::CascadeOptions cascade;
  direction::EstimatorOptions estimators;
  direction::TaskOptions task;

  /// false with a message naming the first bad field.
  bool IsValid(std::string* why = nullptr) const;
};

/// Runs the cascade and the estimators over every frame of a labelled take and records the
/// labelled frames. @throws std::invalid_argument if the take has no labels or models are null.
/// The cascade is training::RunCascade (the training library's own runner).
TakeRecord EvaluateTake(const dataset::Dataset& dataset, const dataset::Take& take,
                        const Models& models, const EvalOptions& options = {});

/// Trains models from the takes of `subjects`. Must be safe to call from several threads at once
/// on the same dataset.
using Trainer = std::function<Models(const dataset::Dataset& dataset,
                                     const std::vector<std::string>& subjects)>;

/// The trainer of pointing-train: training::Train with `options` and only `subjects` selected.
Trainer MakeTrainer(const training::TrainOptions& options = {});

struct FoldResult {
  std::string subject;  ///< the subject tested (left out of training in cross-validation)
  std::vector<TakeRecord> takes;
  Metrics metrics;
  double train_s = 0;  ///< wall time of training, seconds (0 when scoring given models)
  double test_s = 0;   ///< wall time of running the takes, seconds
};

/// What an evaluation run produced (the CLI prints BriefReport on stderr).
struct EvalSummary {
  bool cross_validation = false;
  std::vector<std::string> subjects;        ///< subjects with labelled takes, sorted
  std::vector<FoldResult> folds;            ///< one per subject, in `subjects` order
  Metrics overall;                          ///< over the records of every fold
  std::vector<DirectionBin> per_direction;  ///< over every fold
  std::vector<std::string> warnings;        ///< what was skipped and why, naming the files
  double seconds = 0;                       ///< wall time of the whole run

  std::string BriefReport() const;
};

/// Checks a dataset for evaluation: takes without labels are skipped (a warning naming the take
/// folder), a subject with a single labelled take is named in a warning (its fold tests on that
/// take alone). @throws std::invalid_argument when no take is labelled.
std::vector<std::string> CheckDataset(const dataset::Dataset& dataset);

/// Leave-one-subject-out: for each subject, `train` on all the others and test on its takes.
/// @throws std::invalid_argument with fewer than 2 subjects with labelled takes.
EvalSummary CrossValidate(const dataset::Dataset& dataset, const Trainer& train,
                          const EvalOptions& options = {});

/// Scores `models` on every labelled take; one fold per subject, all with the same models.
EvalSummary ScoreModels(const dataset::Dataset& dataset, const Models& models,
                        const EvalOptions& options = {});

}  // namespace pointing::eval
