// Readers and writers of the recording format. Every reader throws pointing::FileError naming
// the file, the line and column (CSV) or key (YAML), and what was expected.
#pragma once

#include <filesystem>
#include <vector>

#include "dataset/types.h"

namespace pointing::dataset {

std::vector<TrackRow> ReadTracks(const std::filesystem::path& csv, bool* has_shoulders = nullptr,
                                 bool* has_elbows = nullptr);
std::vector<LabelRow> ReadLabels(const std::filesystem::path& csv);
FrameIndex ReadFrames(const std::filesystem::path& csv);
TakeMeta ReadMeta(const std::filesystem::path& yml);
Scene ReadScene(const std::filesystem::path& yml);

struct TrackWriteOptions {
  bool shoulders = false;  ///< write left_/right_shoulder_* columns
  bool elbows = false;     ///< write left_/right_elbow_* columns
};
/// All writers are atomic (temporary file + rename).
void WriteTracks(const std::filesystem::path& csv, const std::vector<TrackRow>& rows,
                 const TrackWriteOptions& options = {});
void WriteLabels(const std::filesystem::path& csv, const std::vector<LabelRow>& rows);
void WriteFrames(const std::filesystem::path& csv, const FrameIndex& frames);
void WriteMeta(const std::filesystem::path& yml, const TakeMeta& meta);
void WriteScene(const std::filesystem::path& yml, const Scene& scene);

struct ReadOptions {
  bool require_labels = false;  ///< throw if labels.csv is missing
};

/// Reads one take folder (tracks.csv required; the rest optional). Checks that labels and frames
/// refer to frames of tracks.csv and that time_s increases.
Take ReadTake(const std::filesystem::path& dir, const ReadOptions& options = {});

/// Reads a dataset: root/scene.yml and every take at root/<subject>/<take>/ (a folder holding
/// tracks.csv).
Dataset ReadDataset(const std::filesystem::path& root, const ReadOptions& options = {});

/// Writes the files of a take that are set (tracks always; labels/meta/frames/scene if present).
/// Creates `take.dir` if needed. Images and calibration.yml are the caller's business.
void WriteTake(const Take& take, const TrackWriteOptions& options = {});

}  // namespace pointing::dataset
