// The evaluation report: DIR/report.json, CSV tables, PNG plots and DIR/report.md
// (docs/evaluation.md documents every key and column).
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "eval/evaluate.h"
#include "eval/metrics.h"

namespace pointing::eval {

/// The metric keys of issue 7 (prr, confusion, tsr, tsr_end_to_end, direction_error_deg,
/// direction_error_eq10_deg, cursor_error_cm, guidance_error_m, delay_s) plus `frames`;
/// a figure without samples is null.
nlohmann::json MetricsToJson(const Metrics& metrics);

/// The whole report.json: the overall metrics, `subjects`, `frames`, `default_estimator` and
/// `folds` (per subject: the same metric keys and `subject`).
nlohmann::json ReportToJson(const EvalSummary& summary, const EvalOptions& options);

struct ReportOptions {
  /// Run training/eval/plots.py (python3-matplotlib) to draw the PNGs; false: CSVs and
  /// report.md only (the plots can be drawn later with the command report.md names).
  bool plots = true;
  /// The plotting script; empty: POINTING_SOURCE_DIR/training/eval/plots.py.
  std::filesystem::path plot_script;
  /// The interpreter; empty: /usr/bin/python3 (Debian's, which has python3-matplotlib) when it
  /// exists, else python3 from PATH.
  std::string python;
};

struct ReportSummary {
  bool plots_drawn = false;
  std::string message;  ///< why the plots were not drawn
};

/// Writes into `dir` (created if needed): report.json, folds.csv, confusion.csv,
/// per_direction.csv, trace.csv (per-frame phases and log-likelihoods), report.md and, when the
/// plotting script runs, confusion.png, direction_error.png, likelihood_trace.png.
/// @throws pointing::FileError if a file cannot be written.
ReportSummary WriteReport(const std::filesystem::path& dir, const EvalSummary& summary,
                          const EvalOptions& options, const std::string& command_line,
                          const ReportOptions& report_options = {});

}  // namespace pointing::eval
