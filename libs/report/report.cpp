#include "report/report.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <regex>
#include <stdexcept>

#include "common/csv.hpp"
#include "common/files.hpp"
#include "common/process.hpp"
#include "report/comparison.hpp"
#include "report/format.hpp"
#include "report/noise_sweep.hpp"
#include "report/residual.hpp"
#include "report/safety.hpp"
#include "report/table1.hpp"

namespace eco::report {
namespace {

namespace fs = std::filesystem;

// One suite's results: IDM and every method that has a file.
struct Suite {
  std::string name;
  std::optional<ResultsFile> idm;
  std::map<std::string, ResultsFile> methods;
  std::string idm_missing;
};

Suite load_suite(const fs::path& dir, const std::string& name, std::ostream& log) {
  Suite s{name, {}, {}, ""};
  const fs::path idm = dir / (name + "-idm.csv");
  if (!fs::exists(idm)) {
    s.idm_missing = "no IDM results file " + idm.filename().string();
    return s;
  }
  s.idm = read_results(idm, "idm");
  log << "eco-report: " << idm.string() << ": " << s.idm->rows.size() << " rows\n";
  for (const auto& m : table1_methods()) {
    const fs::path file = dir / (name + "-" + m.method + ".csv");
    if (!fs::exists(file)) continue;
    s.methods.emplace(m.method, read_results(file, m.method));
    log << "eco-report: " << file.string() << ": " << s.methods.at(m.method).rows.size()
        << " rows\n";
  }
  return s;
}

std::vector<MethodResults> pair_suite(const Suite& s) {
  std::vector<MethodResults> out;
  for (const auto& m : table1_methods()) {
    MethodResults r{m.method, std::nullopt, ""};
    const auto it = s.methods.find(m.method);
    if (!s.idm) {
      r.missing = s.idm_missing;
    } else if (it == s.methods.end()) {
      // The file name only: the report is committed, the results folder's path is local.
      r.missing = "no results file " + s.name + "-" + m.method + ".csv";
    } else {
      r.pairs = pair_with_baseline(it->second, *s.idm);
    }
    out.push_back(std::move(r));
  }
  return out;
}

// IDM first, then the methods in Table 1's order.
std::vector<SafetyRow> suite_safety(const Suite& s) {
  std::vector<LabelledResults> files;
  if (s.idm) files.push_back({"IDM", &*s.idm});
  for (const auto& m : table1_methods()) {
    const auto it = s.methods.find(m.method);
    if (it != s.methods.end()) files.push_back({m.label, &it->second});
  }
  return safety_rows(s.name, files);
}

// The paper's suite once more under control noise: `noisy/paper-<method>-sigma2-<level>.csv`,
// eco-eval with `control_noise.sigma2` set, one safety table per level. IDM commands nothing
// that noise could disturb, so it has no such file.
struct NoisySafety {
  std::string level;  // σ², as in the file name
  std::vector<SafetyRow> rows;
};

std::vector<NoisySafety> noisy_safety(const fs::path& dir, const ResultsFile& idm,
                                      std::ostream& log) {
  std::vector<NoisySafety> out;
  if (!fs::is_directory(dir)) return out;
  const std::regex name(R"(paper-([a-z]+)-sigma2-([0-9.]+)\.csv)");
  std::map<std::string, std::map<std::string, ResultsFile>> by_level;  // σ² → method → results
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string base = e.path().filename().string();
    std::smatch m;
    if (!std::regex_match(base, m, name)) {
      throw std::runtime_error(e.path().string() +
                               ": a file of noisy/ is named paper-METHOD-sigma2-LEVEL.csv");
    }
    const auto& known = table1_methods();
    if (std::none_of(known.begin(), known.end(), [&](const auto& k) { return k.method == m[1]; })) {
      throw std::runtime_error(e.path().string() + ": '" + m[1].str() +
                               "' is none of Table 1's methods");
    }
    ResultsFile results = read_results(e.path(), m[1].str());
    pair_with_baseline(results, idm);  // throws unless it covers the whole suite, as IDM does
    log << "eco-report: " << e.path().string() << ": " << results.rows.size() << " rows\n";
    by_level[m[2].str()].emplace(m[1].str(), std::move(results));
  }
  for (const auto& [level, methods] : by_level) {
    std::vector<LabelledResults> files;
    for (const auto& m : table1_methods()) {
      const auto it = methods.find(m.method);
      if (it != methods.end()) files.push_back({m.label, &it->second});
    }
    out.push_back({level, safety_rows("paper:sigma2=" + level, files)});
  }
  return out;
}

PairFilter split_is(const std::string& split) {
  return [split](const Paired& p) { return p.method.row.split == split; };
}

// MRTL against the nominal controller on one suite, per split where `splits` (the paper's
// suite), else over the whole suite; nothing when either method is missing.
std::vector<ResidualRow> suite_residual(const Suite& s, const std::string& set, bool splits,
                                        const BootstrapOptions& bootstrap) {
  const auto mrtl = s.methods.find("mrtl");
  const auto nominal = s.methods.find("nominal");
  if (mrtl == s.methods.end() || nominal == s.methods.end()) return {};
  const auto pairs = pair_with_baseline(mrtl->second, nominal->second);
  auto rows = residual_rows(set, pairs, {}, bootstrap);
  if (splits) {
    for (const std::string split : {"train", "test"}) {
      const auto part = residual_rows(split, pairs, split_is(split), bootstrap);
      rows.insert(rows.end(), part.begin(), part.end());
    }
  }
  return rows;
}

// profiles.csv: per scenario the context vector and each method's emission benefit (the
// negated CO2 change, higher is better), for the t-SNE performance profiles.
std::string profiles_csv(const std::vector<MethodResults>& methods) {
  std::string out = "scenario_id,approach_id,penetration,left_turn";
  for (const auto& c : context_columns()) out += "," + c;
  out += ",method,co2_benefit_pct\n";
  for (const auto& m : methods) {
    if (!m.pairs || (m.method != "nominal" && m.method != "mrtl")) continue;
    for (const auto& p : *m.pairs) {
      const double a = value(p.method, Metric::co2), b = value(p.baseline, Metric::co2);
      if (!std::isfinite(a) || !std::isfinite(b) || !(b > 0.0)) continue;
      const ResultRow& r = p.method.row;
      std::vector<std::string> f = {r.scenario_id, r.approach_id, csv_number(r.penetration),
                                    r.left_turn};
      for (const double x : r.context) f.push_back(csv_number(x));
      f.push_back(m.method);
      f.push_back(csv_number(-100.0 * (a - b) / b));
      out += csv::join_row(f) + "\n";
    }
  }
  return out;
}

void run_plot(const ReportOptions& o, const std::vector<std::string>& args, std::ostream& log) {
  std::vector<std::string> argv = {o.python, o.plots_script.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  // The image is the last argument of `profiles` and the first of `noise`.
  log << "eco-report: plotting " << (args[0] == "profiles" ? args.back() : args[1]) << "\n";
  const ProcessResult r = run_process(argv);
  if (r.exit_code != 0) {
    // Usually matplotlib or scikit-learn missing from that interpreter: say which one ran.
    throw std::runtime_error("plotting failed (" + o.python + " " + o.plots_script.string() + " " +
                             args[0] + "; needs python3-matplotlib and python3-sklearn):\n" +
                             r.output);
  }
}

struct Cost {
  std::string markdown;
  std::string csv;
};

Cost cost_of(const fs::path& results_dir, const std::vector<const ResultsFile*>& files) {
  Cost c;
  c.csv = "stage,wall_s,episodes,episode_wall_s\n";
  c.markdown =
      markdown_header({"stage", "wall time", "episodes", "episode time summed over workers"});
  const fs::path stages = results_dir / "stages.csv";
  if (fs::exists(stages)) {
    const csv::Table t = csv::read_file(stages);
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double wall = t.number(i, "wall_s");
      c.csv += csv::join_row({t.cell(i, "stage"), csv_number(wall), "", ""}) + "\n";
      c.markdown += markdown_row({t.cell(i, "stage"), fixed(wall, 0) + " s", "", ""});
    }
  }
  for (const ResultsFile* f : files) {
    double episode = 0.0;
    for (const auto& r : f->rows) episode += r.wall_s;
    const std::string name = f->source.filename().string();
    const std::string episodes = std::to_string(f->rows.size());
    c.csv += csv::join_row({"episodes:" + name, "", episodes, csv_number(episode)}) + "\n";
    c.markdown += markdown_row({"episodes of " + name, "", episodes, fixed(episode, 0) + " s"});
  }
  return c;
}

std::string sweep_markdown(const std::vector<SweepPoint>& points) {
  std::string out = markdown_header({"impairment", "level", "method", "scenarios", "CO2 g/veh",
                                     "IDM CO2 g/veh", "change vs IDM (per scenario)", "pooled"});
  for (const auto& p : points) {
    out += markdown_row({p.axis, general(p.level), p.method, std::to_string(p.scenarios),
                         fixed(p.co2_g_per_veh, 2), fixed(p.idm_co2_g_per_veh, 2),
                         pct(p.change.mean_pct), pct(p.change.pooled_pct)});
  }
  return out;
}

}  // namespace

std::string splice_readme(const std::string& readme, const std::string& body,
                          const std::string& name) {
  const auto begin = readme.find(kReadmeBegin);
  const auto end = readme.find(kReadmeEnd);
  if (begin == std::string::npos || end == std::string::npos || end < begin) {
    throw std::runtime_error(name + ": needs the lines '" + std::string(kReadmeBegin) + "' and '" +
                             kReadmeEnd + "', in that order, around the results");
  }
  const auto after_begin = begin + std::string(kReadmeBegin).size();
  return readme.substr(0, after_begin) + "\n" + body + readme.substr(end);
}

void write_report(const ReportOptions& o, std::ostream& log) {
  const PaperTable paper = load_paper_table(o.paper_table);
  const Suite main = load_suite(o.results_dir, "paper", log);
  if (!main.idm) throw std::runtime_error(main.idm_missing + " (the baseline of every table)");
  const Suite wide = load_suite(o.results_dir, "wide", log);
  const auto main_pairs = pair_suite(main);
  const auto wide_pairs = pair_suite(wide);
  fs::create_directories(o.out_dir);

  log << "eco-report: tables (bootstrap: " << o.bootstrap.resamples << " resamples)\n";
  const BootstrapOptions& bs = o.bootstrap;
  const Table1 all = build_table1("all", "neuralmoves", main_pairs, {}, paper, bs);
  const Table1 hbefa = build_table1("all", "hbefa", main_pairs, {}, PaperTable{}, bs);
  // The paper's numbers are over its whole suite with NeuralMOVES: beside that table only.
  const PaperTable none;
  const Table1 train =
      build_table1("train", "neuralmoves", main_pairs, split_is("train"), none, bs);
  const Table1 test = build_table1("test", "neuralmoves", main_pairs, split_is("test"), none, bs);
  const Table1 wider = build_table1("out-of-range", "neuralmoves", wide_pairs, {}, none, bs);
  const Table1 approach_all = build_table1("all", "neuralmoves-approach", main_pairs, {}, none, bs);
  const Table1 approach_test =
      build_table1("test", "neuralmoves-approach", main_pairs, split_is("test"), none, bs);
  std::string csv = table1_csv_header();
  for (const Table1* t : {&all, &hbefa, &train, &test, &wider, &approach_all, &approach_test}) {
    csv += table1_csv_rows(*t);
  }
  write_file_atomically(o.out_dir / "table1.csv", csv);
  write_file_atomically(o.out_dir / "table1.md", table1_markdown(all));

  auto residual = suite_residual(main, "all", true, bs);
  const auto wide_residual = suite_residual(wide, "out-of-range", false, bs);
  residual.insert(residual.end(), wide_residual.begin(), wide_residual.end());
  write_file_atomically(o.out_dir / "residual.csv", residual_csv(residual));

  const auto main_safety = suite_safety(main);
  const auto wide_safety = suite_safety(wide);
  auto all_safety = main_safety;
  all_safety.insert(all_safety.end(), wide_safety.begin(), wide_safety.end());
  const auto noisy = noisy_safety(o.results_dir / "noisy", *main.idm, log);
  for (const auto& n : noisy) all_safety.insert(all_safety.end(), n.rows.begin(), n.rows.end());
  write_file_atomically(o.out_dir / "safety.csv", safety_csv(all_safety));

  log << "eco-report: performance profiles\n";
  write_file_atomically(o.out_dir / "profiles.csv", profiles_csv(main_pairs));

  log << "eco-report: noise sweeps\n";
  const auto sweeps = read_sweeps(o.results_dir / "noise", *main.idm, bs);
  for (const auto& axis : sweep_axes()) {
    write_file_atomically(o.out_dir / (axis.figure + ".csv"), sweep_csv(sweeps, axis.name));
  }

  std::vector<const ResultsFile*> files = {&*main.idm};
  for (const auto& [m, f] : main.methods) files.push_back(&f);
  if (wide.idm) files.push_back(&*wide.idm);
  for (const auto& [m, f] : wide.methods) files.push_back(&f);
  const Cost cost = cost_of(o.results_dir, files);
  write_file_atomically(o.out_dir / "cost.csv", cost.csv);

  if (o.plots) {
    run_plot(o,
             {"profiles", (o.out_dir / "profiles.csv").string(),
              (o.out_dir / "figure3-profiles.png").string()},
             log);
    std::vector<std::string> noise = {"noise", (o.out_dir / "figure4-noise.png").string()};
    std::vector<std::string> spat = {"noise", (o.out_dir / "figure4-spat.png").string()};
    for (const auto& axis : sweep_axes()) {
      auto& target = axis.name.starts_with("spat") ? spat : noise;
      target.push_back((o.out_dir / (axis.figure + ".csv")).string());
      target.push_back(axis.label);
    }
    run_plot(o, noise, log);
    run_plot(o, spat, log);
  }

  // The Markdown report; `images` is the path from the Markdown file to the report folder.
  // Without `details` (the README) the per-cell statistics are left to the report's own file.
  const auto markdown = [&](const std::string& images, bool details) {
    std::string md;
    md +=
        "Generated by `eco-report` from eco-eval's results (`deploy/eco.sh report` regenerates "
        "everything); numbers are changes versus IDM on the same scenarios. **Per scenario**: "
        "the change 100 (m − b) / b of each scenario, averaged over scenarios (every scenario "
        "weighs the same). **Pooled**: the change of the summed values, 100 (Σm − Σb) / Σb "
        "(busy scenarios weigh more). Intervals: 95 % percentile bootstrap over scenarios (" +
        std::to_string(bs.resamples) + " resamples, seed " + std::to_string(bs.seed) +
        "); *improved*: share of scenarios strictly better than IDM. "
        "*IntersectionZoo rule*: a scenario whose throughput falls below IDM's gets no "
        "emission reduction (its CO2 change counts as 0 when it would be negative). Scenarios "
        "without counted trips leave CO2 and speed out; seeds are averaged per scenario first."
        " Paper numbers: `configs/report/paper-table1.yaml`." +
        (details ? std::string()
                 : " Medians, shares improved and intervals of every cell: [the full report](" +
                       images + "README.md).") +
        "\n\n";
    md += "### Table 1: the paper's suite (train and test), NeuralMOVES CO2\n\n" +
          table1_markdown(all, details) + "\n";
    md += "### Held-out and out-of-range scenarios\n\n";
    md += "Train split:\n\n" + table1_markdown(train, details) +
          "\nTest split (held out from "
          "training):\n\n" +
          table1_markdown(test, details) +
          "\nOut-of-range set (`configs/scenarios/wide.yaml`: contexts outside the training "
          "ranges):\n\n" +
          (wide.idm ? table1_markdown(wider, details)
                    : "not evaluated — " + wide.idm_missing + ".\n") +
          "\n";
    md += "### What the residual adds: MRTL against the nominal controller\n\n";
    md += residual.empty()
              ? std::string("Needs both MRTL's and the nominal controller's results.\n\n")
              : "MRTL's change against the nominal controller it corrects, paired on the same "
                "scenarios (the nominal controller as the baseline; intervals as above); *CO2 "
                "lower*: share of scenarios where MRTL emits less. Data: `" +
                    images + "residual.csv`.\n\n" + residual_markdown(residual) + "\n";
    md +=
        "### Safety\n\nSummed over every episode, every vehicle in the network (humans "
        "included): vehicles involved in collisions as SUMO counts them (junctions included), "
        "braking manoeuvres harder than `safety.emergency_decel_m_s2` of the evaluation "
        "config (and of them those by AVs), red-light violations; and AV commands whose speed SUMO "
        "did not deliver as "
        "commanded. The paper's suite:\n\n" +
        safety_markdown(main_safety) +
        (wide.idm ? "\nOut-of-range set:\n\n" + safety_markdown(wide_safety) : std::string());
    for (const auto& n : noisy) {
      md +=
          "\nThe paper's suite under control noise N(0, σ²), σ² = " + n.level +
          " (m/s²)², on every AV command (IDM commands nothing, so it is not in this table):\n\n" +
          safety_markdown(n.rows);
    }
    md += "\n";
    md +=
        "### Second emission model: SUMO's HBEFA3 CO2\n\n" + table1_markdown(hbefa, details) + "\n";
    md +=
        "### IntersectionZoo's accounting: CO2 on the approach alone\n\nNeuralMOVES CO2 emitted "
        "on the studied approach up to the stop line (eco-eval's `approach_co2_g_per_veh`), as "
        "the peer benchmark's analysis counts it; the junction and the exit leg, where a vehicle "
        "that crossed slowly accelerates back to the limit, are left out. Speed and throughput "
        "as above. The paper's suite:\n\n" +
        table1_markdown(approach_all, details) + "\nTest split:\n\n" +
        table1_markdown(approach_test, details) + "\n";
    md +=
        "### Performance profiles (Figure 3)\n\nt-SNE of the scenarios' context vectors "
        "(lane length, inflow, speed limit, lanes, green, red, left-turn treatment, "
        "penetration; standardised), coloured by emission benefit versus IDM (blue: less CO2); "
        "nominal above, MRTL below; (a) 20 % penetration, (b) protected and (c) unprotected "
        "left turns (both penetrations). Data: `" +
        images + "profiles.csv`.\n\n![performance profiles](" + images +
        "figure3-profiles.png)\n\n";
    md +=
        "### Noise robustness (Figure 4)\n\nControl noise N(0, σ²) drawn for every command and "
        "bias noise N(μ, 0.3) drawn once per AV, added to the commanded accelerations; SPaT "
        "delay and loss on the in-process SPaT join. Data: `" +
        images +
        "noise-*.csv`.\n\n![control and "
        "bias noise](" +
        images + "figure4-noise.png)\n![SPaT delay and loss](" + images + "figure4-spat.png)\n\n" +
        (sweeps.empty() ? std::string("No sweep results.\n") : sweep_markdown(sweeps)) + "\n";
    md += "### Cost on this machine\n\n" + cost.markdown;
    return md;
  };
  write_file_atomically(o.out_dir / "README.md", "# Reproduced results\n\n" + markdown("", true));
  if (!o.readme.empty()) {
    const fs::path rel =
        fs::relative(fs::absolute(o.out_dir), fs::absolute(o.readme).parent_path());
    write_file_atomically(
        o.readme, splice_readme(read_text_file(o.readme), markdown(rel.string() + "/", false),
                                o.readme.string()));
    log << "eco-report: results section of " << o.readme.string() << " rewritten\n";
  }
  log << "eco-report: report in " << o.out_dir.string() << "\n";
}

}  // namespace eco::report
