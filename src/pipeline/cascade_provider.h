// The cascade of src/hmm as a PhaseProvider (built only when src/hmm is part of the build).
//
// Adapter between two enum sets that should be unified later: hmm::Phase / hmm::Hand and
// dataset::Phase / dataset::Hand (same names and values).
#pragma once

#include <filesystem>
#include <memory>

#include "dataset/types.h"
#include "hmm/cascade.h"
#include "pipeline/recognizer.h"

namespace pointing::pipeline {

/// `base` with the scene's floor (a point and the unit upward normal) as the body estimate's
/// floor: the body height then comes from the head's height above that floor, and "up" is its
/// normal. Without it the cascade assumes a level camera and a 1.70 m person. Training and
/// evaluation use the same (training::BodyOptionsFor).
hmm::BodyOptions BodyOptionsFor(const dataset::Scene& scene, hmm::BodyOptions base = {});

/// `base` with BodyOptionsFor(scene, base.body).
hmm::CascadeOptions CascadeOptionsFor(const dataset::Scene& scene, hmm::CascadeOptions base = {});

/// The cascade's view of a tracks.csv row, online and in training; a point that is not finite
/// counts as missing.
hmm::BodyFrame ToBodyFrame(const dataset::TrackRow& row);

/// The cascade's output of one frame as the recognizer takes it (phase, pointing hand, mapped
/// hands, and the body estimate's pointing shoulder, filtered head and arm length); the
/// evaluation uses it too, so that both score the same rays.
PhaseEstimate ToPhaseEstimate(const hmm::CascadeOutput& out);

class CascadePhaseProvider final : public PhaseProvider {
 public:
  /// Loads `models_dir`/hemisphere.yml and spotting.yml (hmm/model_io.h); `options` as given
  /// (no floor unless the caller set one: see CascadeOptionsFor).
  /// @throws pointing::FileError for a missing or malformed model file.
  explicit CascadePhaseProvider(const std::filesystem::path& models_dir,
                                const hmm::CascadeOptions& options = {});
  /// The same with the scene's floor (CascadeOptionsFor(scene, options)).
  CascadePhaseProvider(const std::filesystem::path& models_dir, const dataset::Scene& scene,
                       const hmm::CascadeOptions& options = {});
  ~CascadePhaseProvider() override;

  std::string_view name() const override { return "cascade"; }
  PhaseEstimate Step(const dataset::TrackRow& row) override;

 private:
  std::unique_ptr<hmm::Cascade> cascade_;
};

}  // namespace pointing::pipeline
