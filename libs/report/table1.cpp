#include "report/table1.hpp"

#include <cmath>

#include "common/csv.hpp"
#include "config/yaml_section.hpp"
#include "report/format.hpp"

namespace eco::report {

PaperTable load_paper_table(const std::filesystem::path& file) {
  const config::Section root = config::load_file(file);
  PaperTable t;
  t.source = root.text("source");
  const config::Section methods = root.section("methods");
  for (const auto& m : table1_methods()) {
    const config::Section method = methods.section(m.method);
    for (const double pen : table1_penetrations()) {
      const std::string key = pen < 0.5 ? "p20" : "p100";
      const config::Section cell = method.section(key);
      for (const char* metric : {"co2", "speed", "throughput"}) {
        t.cells[{m.method, pen, metric}] = cell.number(metric, {-1000, 1000});
      }
      cell.reject_unknown_keys();
    }
    method.reject_unknown_keys();
  }
  methods.reject_unknown_keys();
  root.reject_unknown_keys();
  return t;
}

const std::vector<MethodLabel>& table1_methods() {
  static const std::vector<MethodLabel> m = {
      {"mtl", "Multi-task learning"}, {"nominal", "Nominal policy"}, {"mrtl", "MRTL"}};
  return m;
}

const std::vector<double>& table1_penetrations() {
  static const std::vector<double> p = {0.2, 1.0};
  return p;
}

namespace {

Metric emission_metric(const std::string& model) {
  if (model == "hbefa") return Metric::sumo_co2;
  return model == "neuralmoves-approach" ? Metric::approach_co2 : Metric::co2;
}

std::string label_of(const std::string& method) {
  for (const auto& m : table1_methods()) {
    if (m.method == method) return m.label;
  }
  return method;
}

const Cell* find(const Table1& t, const std::string& method, double pen, const std::string& m) {
  for (const auto& c : t.cells) {
    if (c.method == method && c.penetration == pen && c.metric == m) return &c;
  }
  return nullptr;
}

}  // namespace

Table1 build_table1(std::string set, std::string emission_model, std::vector<MethodResults> methods,
                    const PairFilter& keep, const PaperTable& paper,
                    const BootstrapOptions& bootstrap) {
  Table1 t{std::move(set), std::move(emission_model), std::move(methods), {}};
  const Metric emission = emission_metric(t.emission_model);
  for (const auto& m : t.methods) {
    if (!m.pairs) continue;
    for (const double pen : table1_penetrations()) {
      const PairFilter at_pen = [&](const Paired& p) {
        return std::abs(p.method.row.penetration - pen) < 1e-9 && (!keep || keep(p));
      };
      const auto paper_cell = [&](const std::string& metric) -> std::optional<double> {
        const auto it = paper.cells.find({m.method, pen, metric});
        if (it == paper.cells.end()) return std::nullopt;
        return it->second;
      };
      t.cells.push_back({m.method, pen, "co2",
                         metric_change(*m.pairs, emission, at_pen, false, bootstrap),
                         paper_cell("co2")});
      t.cells.push_back({m.method,
                         pen,
                         "co2_zoo",
                         metric_change(*m.pairs, emission, at_pen, true, bootstrap),
                         {}});
      t.cells.push_back({m.method, pen, "speed",
                         metric_change(*m.pairs, Metric::speed, at_pen, false, bootstrap),
                         paper_cell("speed")});
      t.cells.push_back({m.method, pen, "throughput",
                         metric_change(*m.pairs, Metric::throughput, at_pen, false, bootstrap),
                         paper_cell("throughput")});
    }
  }
  return t;
}

std::string table1_markdown(const Table1& t, bool details) {
  std::string out = markdown_header({"method", "20 %: CO2 ↓", "speed ↑", "throughput ↑",
                                     "100 %: CO2 ↓", "speed ↑", "throughput ↑"});
  const auto with_pooled = [](const Cell& c) {
    return pct(c.stats.mean_pct) + " (pooled " + pct(c.stats.pooled_pct) + ")";
  };
  for (const auto& m : t.methods) {
    std::vector<std::string> row = {label_of(m.method)};
    for (const double pen : table1_penetrations()) {
      for (const char* metric : {"co2", "speed", "throughput"}) {
        const Cell* c = find(t, m.method, pen, metric);
        row.push_back(c ? with_pooled(*c) : "not evaluated");
      }
    }
    out += markdown_row(row);
  }
  for (const auto& m : t.methods) {
    if (!m.pairs) continue;
    bool any = false;
    std::vector<std::string> row = {label_of(m.method) + " (paper)"};
    for (const double pen : table1_penetrations()) {
      for (const char* metric : {"co2", "speed", "throughput"}) {
        const Cell* c = find(t, m.method, pen, metric);
        any = any || (c && c->paper_pct);
        row.push_back(c && c->paper_pct ? pct(*c->paper_pct) : "–");
      }
    }
    if (any) out += markdown_row(row);
  }
  for (const auto& m : t.methods) {
    if (!m.pairs) continue;
    std::vector<std::string> row = {label_of(m.method) + ", IntersectionZoo rule"};
    for (const double pen : table1_penetrations()) {
      const Cell* c = find(t, m.method, pen, "co2_zoo");
      row.insert(row.end(), {c ? with_pooled(*c) : "–", "", ""});
    }
    out += markdown_row(row);
  }
  for (const auto& m : t.methods) {
    if (!m.pairs) out += "\n" + label_of(m.method) + ": not evaluated — " + m.missing + ".\n";
  }
  if (!details) return out;
  out += "\n" + markdown_header({"method", "penetration", "metric", "scenarios",
                                 "per-scenario mean [95 % CI]", "pooled [95 % CI]", "median",
                                 "improved", "paper"});
  const auto interval = [](double mid, double lo, double hi) {
    return pct(mid) + " [" + pct(lo) + ", " + pct(hi) + "]";
  };
  for (const auto& c : t.cells) {
    const auto& s = c.stats;
    out += markdown_row({label_of(c.method), fixed(100.0 * c.penetration, 0) + " %",
                         c.metric == "co2_zoo" ? "CO2, IntersectionZoo rule" : c.metric,
                         std::to_string(s.n), interval(s.mean_pct, s.mean_lo, s.mean_hi),
                         interval(s.pooled_pct, s.pooled_lo, s.pooled_hi), pct(s.median_pct),
                         fixed(100.0 * s.share_improved, 1) + " %",
                         c.paper_pct ? pct(*c.paper_pct) : "–"});
  }
  return out;
}

std::string table1_csv_header() {
  return std::string("set,emission_model,method,penetration,metric,status,") + kChangeCsvColumns +
         ",paper_pct\n";
}

std::string table1_csv_rows(const Table1& t) {
  std::string out;
  for (const auto& m : t.methods) {
    if (m.pairs) continue;
    for (const double pen : table1_penetrations()) {
      out += csv::join_row({t.set, t.emission_model, m.method, csv_number(pen), "co2",
                            "not_evaluated", "0", "", "", "", "", "", "", "", "", ""}) +
             "\n";
    }
  }
  for (const auto& c : t.cells) {
    std::vector<std::string> row = {
        t.set, t.emission_model, c.method, csv_number(c.penetration), c.metric, "ok"};
    for (auto& cell : change_csv_cells(c.stats)) row.push_back(std::move(cell));
    row.push_back(c.paper_pct ? csv_number(*c.paper_pct) : "");
    out += csv::join_row(row) + "\n";
  }
  return out;
}

}  // namespace eco::report
