#pragma once
// eco-report: eco-eval's results folder in, the reproduced results out (Markdown, CSV, PNG).
//
// The results folder: `<suite>-<method>.csv` for the suites `paper` (its split column gives the
// train and test sets) and `wide` (the out-of-range set), methods idm (required for `paper`),
// mtl, nominal, mrtl (each optional: a missing one is reported as not evaluated); `noise/` with
// the sweeps (report/noise_sweep.hpp); `noisy/paper-<method>-sigma2-<level>.csv`, the whole
// paper suite under that control noise, for its safety table; `stages.csv` (stage,wall_s) with
// the regeneration's stage times, optional.
#include <filesystem>
#include <ostream>
#include <string>

#include "report/statistics.hpp"

namespace eco::report {

struct ReportOptions {
  std::filesystem::path results_dir;
  std::filesystem::path out_dir;
  std::filesystem::path paper_table;   // configs/report/paper-table1.yaml
  std::filesystem::path plots_script;  // services/report/plots.py
  // Debian's interpreter, the one python3-matplotlib and python3-sklearn install into (a python3
  // earlier on PATH, e.g. a pyenv one, may lack them).
  std::string python = "/usr/bin/python3";
  bool plots = true;
  // A Markdown file whose text between the markers below is replaced by the report, with image
  // links made relative to it (the repository's README).
  std::filesystem::path readme;
  BootstrapOptions bootstrap;
};

inline constexpr const char* kReadmeBegin = "<!-- results:begin (written by eco-report) -->";
inline constexpr const char* kReadmeEnd = "<!-- results:end -->";

// Writes the report into out_dir; progress lines go to `log`. Throws on bad input, naming the
// file.
void write_report(const ReportOptions& options, std::ostream& log);

// The text of `readme` with the part between the markers replaced by `body`; throws when the
// markers are missing or out of order.
std::string splice_readme(const std::string& readme, const std::string& body,
                          const std::string& name);

}  // namespace eco::report
