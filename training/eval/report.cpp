#include "eval/report.h"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <vector>

#include "common/atomic_file.h"
#include "common/check.h"

namespace pointing::eval {
namespace {

using nlohmann::json;

json Opt(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

std::string Csv(const std::optional<double>& v, int precision = 6) {
  if (!v) return "";
  std::ostringstream s;
  s << std::setprecision(precision) << *v;
  return s.str();
}

std::string Pct(const std::optional<double>& v) {
  if (!v) return "null";
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << 100.0 * *v << " %";
  return s.str();
}

std::string Num(const std::optional<double>& v, int precision = 2) {
  if (!v) return "null";
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << *v;
  return s.str();
}

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

}  // namespace

json MetricsToJson(const Metrics& m) {
  json j;
  j["frames"] = m.frames;
  j["prr"] = Opt(m.prr);
  json confusion = json::array();
  for (const auto& row : m.confusion) {
    json r = json::array();
    for (const auto& v : row) r.push_back(Opt(v));
    confusion.push_back(r);
  }
  j["confusion"] = confusion;
  j["tsr"] = Opt(m.tsr);
  j["tsr_end_to_end"] = Opt(m.tsr_end_to_end);
  for (const auto* key : {"direction_error_deg", "direction_error_eq10_deg"}) {
    const auto& table = std::string(key) == "direction_error_deg" ? m.direction_error_deg
                                                                  : m.direction_error_eq10_deg;
    json scales = json::object();
    for (const auto scale : kScales) {
      json per = json::object();
      const auto it = table.find(std::string(scale));
      for (const auto name : kEstimators) {
        per[std::string(name)] =
            it == table.end() ? json(nullptr) : Opt(it->second.at(std::string(name)));
      }
      per["default"] = it == table.end() ? json(nullptr) : Opt(it->second.at("default"));
      scales[std::string(scale)] = per;
    }
    j[key] = scales;
  }
  j["cursor_error_cm"] = Opt(m.cursor_error_cm);
  j["guidance_error_m"] = Opt(m.guidance_error_m);
  j["delay_s"] = Opt(m.delay_s);
  return j;
}

json ReportToJson(const EvalSummary& summary, const EvalOptions& options) {
  json j = MetricsToJson(summary.overall);
  j["subjects"] = summary.subjects;
  j["default_estimator"] = options.default_estimator;
  json folds = json::array();
  for (const auto& fold : summary.folds) {
    json f = MetricsToJson(fold.metrics);
    f["subject"] = fold.subject;
    folds.push_back(f);
  }
  j["folds"] = folds;
  return j;
}

namespace {

void WriteFoldsCsv(const std::filesystem::path& path, const EvalSummary& summary) {
  WriteFileAtomically(path, [&](std::ostream& out) {
    out << "subject,frames,prr,non_gesture_recall,move_to_recall,point_to_recall,tsr,"
           "tsr_end_to_end,tsr_frames,large_default_deg,small_default_deg,large_hmm_deg,"
           "small_hmm_deg,large_head_hand_deg,small_head_hand_deg,cursor_error_cm,cursor_frames,"
           "guidance_error_m,guidance_frames,delay_s,onsets,missed_onsets,hand_accuracy,train_s,"
           "test_s\n";
    for (const auto& f : summary.folds) {
      const Metrics& m = f.metrics;
      const auto& d = m.direction_error_deg;
      out << f.subject << ',' << m.frames << ',' << Csv(m.prr) << ',' << Csv(m.confusion[0][0])
          << ',' << Csv(m.confusion[1][1]) << ',' << Csv(m.confusion[2][2]) << ',' << Csv(m.tsr)
          << ',' << Csv(m.tsr_end_to_end) << ',' << m.tsr_frames << ','
          << Csv(d.at("large").at("default")) << ',' << Csv(d.at("small").at("default")) << ','
          << Csv(d.at("large").at("hmm")) << ',' << Csv(d.at("small").at("hmm")) << ','
          << Csv(d.at("large").at("head_hand")) << ',' << Csv(d.at("small").at("head_hand")) << ','
          << Csv(m.cursor_error_cm) << ',' << m.cursor_frames << ',' << Csv(m.guidance_error_m)
          << ',' << m.guidance_frames << ',' << Csv(m.delay_s) << ',' << m.onsets << ','
          << m.missed_onsets << ',' << Csv(f.train_s, 4) << ',' << Csv(f.test_s, 4) << '\n';
    }
  });
}

void WriteConfusionCsv(const std::filesystem::path& path, const Metrics& m) {
  static constexpr const char* kNames[] = {"non_gesture", "move_to", "point_to"};
  WriteFileAtomically(path, [&](std::ostream& out) {
    out << "truth,decided,frames,fraction\n";
    for (int r = 0; r < kPhases; ++r) {
      for (int c = 0; c < kPhases; ++c) {
        out << kNames[r] << ',' << kNames[c] << ',' << m.confusion_counts[r][c] << ','
            << Csv(m.confusion[r][c]) << '\n';
      }
    }
  });
}

void WritePerDirectionCsv(const std::filesystem::path& path,
                          const std::vector<DirectionBin>& bins) {
  WriteFileAtomically(path, [&](std::ostream& out) {
    out << "scale,estimator,axis,angle_deg,frames,error_deg,error_eq10_deg\n";
    for (const auto& b : bins) {
      out << b.scale << ',' << b.estimator << ',' << b.axis << ',' << b.angle_deg << ',' << b.frames
          << ',' << Csv(b.error_deg) << ',' << Csv(b.error_eq10_deg) << '\n';
    }
  });
}

void WriteTraceCsv(const std::filesystem::path& path, const EvalSummary& summary) {
  WriteFileAtomically(path, [&](std::ostream& out) {
    out << "subject,take,session,frame,time_s,truth,phase,carried,ll_non_gesture,ll_move_to,"
           "ll_point_to\n";
    for (const auto& fold : summary.folds) {
      for (const auto& take : fold.takes) {
        for (const auto& f : take.frames) {
          out << take.subject << ',' << take.take << ',' << take.session << ',' << f.frame << ','
              << std::setprecision(9) << f.time_s << ',' << dataset::ToString(f.label.phase) << ','
              << dataset::ToString(f.phase) << ',' << (f.carried ? 1 : 0);
          for (int c = 0; c < kPhases; ++c) {
            out << ',';
            if (f.log_likelihoods) out << std::setprecision(7) << (*f.log_likelihoods)[c];
          }
          out << '\n';
        }
      }
    }
  });
}

std::string ReportMarkdown(const EvalSummary& s, const EvalOptions& options,
                           const std::string& command_line, const ReportSummary& plots) {
  const Metrics& m = s.overall;
  std::ostringstream md;
  md << "# Evaluation report\n\n";
  md << "Command: `" << command_line << "`\n\n";
  md << (s.cross_validation ? "Leave-one-subject-out cross-validation"
                            : "Given models scored on every subject")
     << " over " << s.subjects.size() << " subjects, " << m.frames << " labelled frames, "
     << Num(s.seconds, 1) << " s wall time. Default estimator: `" << options.default_estimator
     << "`. Key definitions: docs/evaluation.md.\n\n";
  if (!s.warnings.empty()) {
    md << "Warnings:\n\n";
    for (const auto& w : s.warnings) md << "- " << w << "\n";
    md << "\n";
  }
  md << "## Overall\n\n| metric | value | paper |\n|---|---|---|\n";
  md << "| prr | " << Pct(m.prr) << " | 89.2 % |\n";
  md << "| tsr | " << Pct(m.tsr) << " (" << m.tsr_frames << " frames) | 99.3 % |\n";
  md << "| tsr_end_to_end | " << Pct(m.tsr_end_to_end) << " | |\n";
  md << "| confusion diagonal (non_gesture / move_to / point_to) | " << Pct(m.confusion[0][0])
     << " / " << Pct(m.confusion[1][1]) << " / " << Pct(m.confusion[2][2])
     << " | 99.5 / 67.9 / 89.6 % |\n";
  md << "| cursor_error_cm | " << Num(m.cursor_error_cm) << " (" << m.cursor_frames
     << " frames) | |\n";
  md << "| guidance_error_m | " << Num(m.guidance_error_m) << " (" << m.guidance_frames
     << " frames) | |\n";
  md << "| delay_s (median) | " << Num(m.delay_s) << " (" << m.onsets << " onsets, "
     << m.missed_onsets << " never decided point_to) | |\n";
  md << "| pointing hand chosen right (diagnostic) | " << Pct(m.hand_accuracy) << " | |\n\n";

  md << "## Confusion (rows = truth, row-normalised)\n\n| truth \\ decided | non_gesture | "
        "move_to | point_to | frames |\n|---|---|---|---|---|\n";
  static constexpr const char* kNames[] = {"non_gesture", "move_to", "point_to"};
  for (int r = 0; r < kPhases; ++r) {
    std::int64_t n = 0;
    md << "| " << kNames[r];
    for (int c = 0; c < kPhases; ++c) {
      md << " | " << Pct(m.confusion[r][c]);
      n += m.confusion_counts[r][c];
    }
    md << " | " << n << " |\n";
  }
  md << "\n## Direction error (mean angle, degrees; eq. 10 in brackets)\n\n"
        "| estimator | large | small | paper large | paper small |\n|---|---|---|---|---|\n";
  const std::map<std::string, std::pair<std::string, std::string>> paper = {
      {"hmm", {"7.2", "18.7"}},
      {"head_hand", {"14.6", "37.2"}},
      {"shoulder_hand", {"24.6", "48.3"}}};
  std::vector<std::string> names(kEstimators.begin(), kEstimators.end());
  names.push_back("default");
  for (const auto& name : names) {
    md << "| " << name;
    for (const auto scale : kScales) {
      const std::string sc(scale);
      md << " | " << Num(m.direction_error_deg.at(sc).at(name), 1) << " ("
         << Num(m.direction_error_eq10_deg.at(sc).at(name), 1) << ", "
         << m.direction_frames.at(sc).at(name) << " frames)";
    }
    const auto p = paper.find(name);
    md << " | " << (p != paper.end() ? p->second.first : "") << " | "
       << (p != paper.end() ? p->second.second : "") << " |\n";
  }
  // The marker sessions (stage-1 training, 5 cm markers 10-20 deg apart) and the cascade sessions
  // (room objects, the paper's TSR setting) behave very differently; show them apart.
  std::map<std::string, std::vector<const TakeRecord*>> by_session;
  for (const auto& f : s.folds) {
    for (const auto& t : f.takes) by_session[t.session].push_back(&t);
  }
  MetricsOptions mo;
  mo.default_estimator = EstimatorIndex(options.default_estimator);
  md << "\n## Per session\n\n| session | frames | prr | tsr (frames) | default large | default "
        "small | head_hand large | head_hand small |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& [session, takes] : by_session) {
    const Metrics sm = ComputeMetrics(takes, mo);
    const auto& d = sm.direction_error_deg;
    md << "| " << session << " | " << sm.frames << " | " << Pct(sm.prr) << " | " << Pct(sm.tsr)
       << " (" << sm.tsr_frames << ") | " << Num(d.at("large").at("default"), 1) << " | "
       << Num(d.at("small").at("default"), 1) << " | " << Num(d.at("large").at("head_hand"), 1)
       << " | " << Num(d.at("small").at("head_hand"), 1) << " |\n";
  }
  md << "\n## Per subject\n\n| subject | frames | prr | move_to recall | tsr | default large | "
        "default small | delay_s | train s | test s |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& f : s.folds) {
    const auto& d = f.metrics.direction_error_deg;
    md << "| " << f.subject << " | " << f.metrics.frames << " | " << Pct(f.metrics.prr) << " | "
       << Pct(f.metrics.confusion[1][1]) << " | " << Pct(f.metrics.tsr) << " | "
       << Num(d.at("large").at("default"), 1) << " | " << Num(d.at("small").at("default"), 1)
       << " | " << Num(f.metrics.delay_s) << " | " << Num(f.train_s, 1) << " | " << Num(f.test_s, 1)
       << " |\n";
  }
  md << "\n## Plots\n\n";
  if (plots.plots_drawn) {
    md << "![Direction error per direction (paper Fig. 15)](direction_error.png)\n\n";
    md << "![Confusion matrix (paper Table 3)](confusion.png)\n\n";
    md << "![Log-likelihood trace (paper Fig. 16)](likelihood_trace.png)\n\n";
  } else {
    md << "Not drawn (" << plots.message
       << "). Draw them with `/usr/bin/python3 training/eval/plots.py "
       << "REPORT_DIR`.\n\n";
  }
  md << "Tables: `folds.csv` (per subject), `confusion.csv`, `per_direction.csv` (Fig. 15), "
        "`trace.csv` (per-frame phases and log-likelihoods, Fig. 16).\n";
  return md.str();
}

}  // namespace

ReportSummary WriteReport(const std::filesystem::path& dir, const EvalSummary& summary,
                          const EvalOptions& options, const std::string& command_line,
                          const ReportOptions& report_options) {
  CreateOutputFolder(dir, "report");
  WriteFileAtomically(dir / "report.json", ReportToJson(summary, options).dump(2) + "\n");
  WriteFoldsCsv(dir / "folds.csv", summary);
  WriteConfusionCsv(dir / "confusion.csv", summary.overall);
  WritePerDirectionCsv(dir / "per_direction.csv", summary.per_direction);
  WriteTraceCsv(dir / "trace.csv", summary);

  ReportSummary result;
  if (!report_options.plots) {
    result.message = "plots switched off";
  } else {
    const std::filesystem::path script =
        report_options.plot_script.empty()
            ? std::filesystem::path(POINTING_SOURCE_DIR) / "training" / "eval" / "plots.py"
            : report_options.plot_script;
    if (!std::filesystem::exists(script)) {
      result.message = script.string() + " not found";
    } else {
      std::string python = report_options.python;
      if (python.empty()) {
        python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
      }
      const std::string command = ShellQuote(python) + " " + ShellQuote(script.string()) + " " +
                                  ShellQuote(dir.string()) + " 1>&2";
      const int rc = std::system(command.c_str());
      if (rc == 0) {
        result.plots_drawn = true;
      } else {
        result.message = "`" + command + "` exited with status " + std::to_string(rc);
      }
    }
    if (!result.plots_drawn) spdlog::warn("plots not drawn: {}", result.message);
  }
  WriteFileAtomically(dir / "report.md", ReportMarkdown(summary, options, command_line, result));
  return result;
}

}  // namespace pointing::eval
