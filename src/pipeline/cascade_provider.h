// The cascade of src/hmm as a PhaseProvider (built only when src/hmm is part of the build).
//
// Adapter between two enum sets that should be unified later: hmm::Phase / hmm::Hand and
// dataset::Phase / dataset::Hand (same names and values).
#pragma once

#include <filesystem>
#include <memory>

#include "pipeline/recognizer.h"

namespace pointing::hmm {
class Cascade;
struct CascadeOptions;
}  // namespace pointing::hmm

namespace pointing::pipeline {

class CascadePhaseProvider final : public PhaseProvider {
 public:
  /// Loads `models_dir`/hemisphere.yml and spotting.yml (hmm/model_io.h).
  /// @throws pointing::FileError for a missing or malformed model file.
  explicit CascadePhaseProvider(const std::filesystem::path& models_dir);
  CascadePhaseProvider(const std::filesystem::path& models_dir, const hmm::CascadeOptions& options);
  ~CascadePhaseProvider() override;

  std::string_view name() const override { return "cascade"; }
  PhaseEstimate Step(const dataset::TrackRow& row) override;

 private:
  std::unique_ptr<hmm::Cascade> cascade_;
};

}  // namespace pointing::pipeline
