// eco-report: turns eco-eval's results files into the reproduced results of the paper (Table 1,
// the splits, the performance profiles, the noise sweeps, a second emission model, the cost).
#include <CLI/CLI.hpp>
#include <iostream>

#include "report/report.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Write the results report from eco-eval's results files"};
  eco::report::ReportOptions o;
  o.paper_table = ECO_PAPER_TABLE;
  o.plots_script = ECO_PLOTS_SCRIPT;
  std::string results, out, paper = o.paper_table.string(), plots = o.plots_script.string(), readme;
  app.add_option("--results", results,
                 "Folder of results: paper-METHOD.csv, wide-METHOD.csv, noise/, stages.csv")
      ->required()
      ->check(CLI::ExistingDirectory);
  app.add_option("--out", out, "Report folder (docs/results)")->required();
  app.add_option("--paper", paper, "The paper's Table 1 (YAML)")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  app.add_option("--plots", plots, "Plotting script (matplotlib, scikit-learn)")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  app.add_option("--python", o.python, "Python interpreter for the plots")->capture_default_str();
  app.add_option("--readme", readme,
                 "Markdown file whose results section (between the eco-report markers) is "
                 "rewritten with the report");
  app.add_option("--resamples", o.bootstrap.resamples, "Bootstrap resamples")
      ->capture_default_str()
      ->check(CLI::Range(100, 100000));
  app.add_option("--seed", o.bootstrap.seed, "Bootstrap seed")->capture_default_str();
  bool no_plots = false;
  app.add_flag("--no-plots", no_plots, "Tables and CSV files only");
  CLI11_PARSE(app, argc, argv);
  o.results_dir = results;
  o.out_dir = out;
  o.paper_table = paper;
  o.plots_script = plots;
  o.readme = readme;
  o.plots = !no_plots;
  try {
    eco::report::write_report(o, std::cerr);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "eco-report: error: " << e.what() << "\n";
    return 2;
  }
}
