// The report's statistics on small synthetic results whose numbers are worked out by hand.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "report/comparison.hpp"
#include "report/residual.hpp"
#include "report/results_file.hpp"
#include "report/safety.hpp"
#include "report/statistics.hpp"
#include "report/table1.hpp"
#include "test_support.hpp"

namespace eco::report {
namespace {

namespace fs = std::filesystem;

struct Row {
  std::string id;
  double penetration, co2, speed, throughput;
  std::string split = "train";
  long collisions = 0, emergency_brakes = 0, red_light_violations = 0, limited_commands = 0;
  long av_emergency_brakes = 0;
};

const char* kHeader =
    "scenario_id,approach_id,method,penetration,seed,split,lane_length_m,inflow_veh_h,"
    "speed_limit_m_s,lanes,green_s,red_s,left_turn,co2_g_per_veh,sumo_co2_g_per_veh,"
    "mean_speed_m_s,throughput_veh_h,vehicles_counted,collisions,emergency_brakes,"
    "av_emergency_brakes,red_light_violations,limited_commands,wall_s\n";

// Per process, as ctest runs the cases in parallel, each in its own process; removed at exit.
const fs::path& scratch_dir() {
  struct Scratch {
    fs::path dir = fs::temp_directory_path() / ("eco-report-test-" + std::to_string(::getpid()));
    ~Scratch() {
      std::error_code ignored;
      fs::remove_all(dir, ignored);
    }
  };
  static const Scratch scratch;
  return scratch.dir;
}

fs::path write_results(const std::string& name, const std::string& method,
                       const std::vector<Row>& rows, const char* header = kHeader) {
  const fs::path dir = scratch_dir();
  fs::create_directories(dir);
  const fs::path file = dir / name;
  std::ofstream out(file);
  out << header;
  for (const auto& r : rows) {
    // HBEFA CO2 is twice NeuralMOVES' here, so its changes are the same.
    out << r.id << "," << r.id.substr(0, 2) << "," << method << "," << r.penetration << ",0,"
        << r.split << ",100,700,12,1,25,25,none," << r.co2 << "," << 2 * r.co2 << "," << r.speed
        << "," << r.throughput << ",50," << r.collisions << "," << r.emergency_brakes << ","
        << r.av_emergency_brakes << "," << r.red_light_violations << "," << r.limited_commands
        << ",0.5\n";
  }
  return file;
}

// Three scenarios at 20 %, by hand (method vs IDM):
//   s1: CO2 90 vs 100 (−10 %), speed 11 vs 10 (+10 %), throughput 1000 vs 1000 (0 %)
//   s2: CO2 220 vs 200 (+10 %), speed 9 vs 10 (−10 %), throughput 1100 vs 1000 (+10 %)
//   s3: CO2 80 vs 100 (−20 %), speed 5 vs 5 (0 %), throughput 450 vs 500 (−10 %)
const std::vector<Row> kIdm = {
    {"s1", 0.2, 100, 10, 1000}, {"s2", 0.2, 200, 10, 1000}, {"s3", 0.2, 100, 5, 500, "test"}};
const std::vector<Row> kNominal = {
    {"s1", 0.2, 90, 11, 1000}, {"s2", 0.2, 220, 9, 1100}, {"s3", 0.2, 80, 5, 450, "test"}};

std::vector<Paired> paired() {
  return pair_with_baseline(read_results(write_results("nominal.csv", "nominal", kNominal)),
                            read_results(write_results("idm.csv", "idm", kIdm)));
}

TEST(ReportStatistics, PerScenarioAndPooledChangesByHand) {
  const auto pairs = paired();
  const ChangeStats co2 = metric_change(pairs, Metric::co2, {}, false, {});
  EXPECT_EQ(co2.n, 3u);
  EXPECT_NEAR(co2.mean_pct, (-10.0 + 10.0 - 20.0) / 3.0, 1e-12);        // −6.67 %
  EXPECT_NEAR(co2.pooled_pct, 100.0 * (390.0 - 400.0) / 400.0, 1e-12);  // −2.5 %
  EXPECT_NEAR(co2.median_pct, -10.0, 1e-12);
  EXPECT_NEAR(co2.share_improved, 2.0 / 3.0, 1e-12);  // lower is better: s1, s3

  const ChangeStats speed = metric_change(pairs, Metric::speed, {}, false, {});
  EXPECT_NEAR(speed.mean_pct, 0.0, 1e-12);
  EXPECT_NEAR(speed.pooled_pct, 0.0, 1e-12);
  EXPECT_NEAR(speed.share_improved, 1.0 / 3.0, 1e-12);  // higher is better: s1; s3 ties

  const ChangeStats thr = metric_change(pairs, Metric::throughput, {}, false, {});
  EXPECT_NEAR(thr.mean_pct, 0.0, 1e-12);
  EXPECT_NEAR(thr.pooled_pct, 100.0 * (2550.0 - 2500.0) / 2500.0, 1e-12);  // +2 %
  EXPECT_NEAR(thr.median_pct, 0.0, 1e-12);

  // The second emission model goes through the same arithmetic.
  const ChangeStats hbefa = metric_change(pairs, Metric::sumo_co2, {}, false, {});
  EXPECT_NEAR(hbefa.mean_pct, co2.mean_pct, 1e-12);
}

TEST(ReportStatistics, IntersectionZooRuleDropsReductionsWhereThroughputFell) {
  // s3 cut CO2 by 20 % but lost 10 % throughput: its reduction counts as none.
  const ChangeStats zoo = metric_change(paired(), Metric::co2, {}, true, {});
  EXPECT_NEAR(zoo.mean_pct, (-10.0 + 10.0 + 0.0) / 3.0, 1e-12);
  EXPECT_NEAR(zoo.pooled_pct, 100.0 * (90.0 + 220.0 + 100.0 - 400.0) / 400.0, 1e-12);  // +2.5 %
  EXPECT_NEAR(zoo.share_improved, 1.0 / 3.0, 1e-12);
}

// The same results with the approach-only CO2 appended as a last column: `share` of each
// scenario's CO2 (the rest emitted past the stop line).
fs::path with_approach_co2(const fs::path& file, const std::vector<Row>& rows,
                           const std::vector<double>& share) {
  std::ifstream in(file);
  std::string line, text;
  std::getline(in, line);
  text = line + ",approach_co2_g_per_veh\n";
  for (std::size_t i = 0; std::getline(in, line); ++i) {
    text += line + "," + std::to_string(share.at(i) * rows.at(i).co2) + "\n";
  }
  const fs::path out = file.parent_path() / ("approach-" + file.filename().string());
  std::ofstream(out) << text;
  return out;
}

TEST(ReportStatistics, TheApproachOnlyCo2IsReadWherePresent) {
  // IDM emits half of its CO2 on the approach everywhere; the nominal s1 and s3 as much (−10 %,
  // −20 %), s2 a quarter: 55 against 100 on the approach, −45 %.
  const auto idm = write_results("idm.csv", "idm", kIdm);
  const auto nominal = write_results("nominal.csv", "nominal", kNominal);
  const auto pairs =
      pair_with_baseline(read_results(with_approach_co2(nominal, kNominal, {0.5, 0.25, 0.5})),
                         read_results(with_approach_co2(idm, kIdm, {0.5, 0.5, 0.5})));
  const ChangeStats approach = metric_change(pairs, Metric::approach_co2, {}, false, {});
  EXPECT_EQ(approach.n, 3u);
  EXPECT_NEAR(approach.mean_pct, (-10.0 - 45.0 - 20.0) / 3.0, 1e-9);
  // Results written before the column existed are still read; the measure is just not in them.
  const ChangeStats older = metric_change(paired(), Metric::approach_co2, {}, false, {});
  EXPECT_EQ(older.n, 0u);
  EXPECT_EQ(metric_change(paired(), Metric::co2, {}, false, {}).n, 3u);
}

TEST(ReportStatistics, FiltersSelectSplits) {
  const auto pairs = paired();
  const ChangeStats test = metric_change(
      pairs, Metric::co2, [](const Paired& p) { return p.method.row.split == "test"; }, false, {});
  EXPECT_EQ(test.n, 1u);
  EXPECT_NEAR(test.mean_pct, -20.0, 1e-12);
}

TEST(ReportStatistics, BootstrapIsSeededAndBracketsTheEstimate) {
  const std::vector<double> m = {90, 220, 80, 105, 99, 130}, b = {100, 200, 100, 100, 100, 120};
  const ChangeStats a = change_stats(m, b, true, {500, 7});
  const ChangeStats again = change_stats(m, b, true, {500, 7});
  const ChangeStats other = change_stats(m, b, true, {500, 8});
  EXPECT_EQ(a.mean_lo, again.mean_lo);
  EXPECT_EQ(a.pooled_hi, again.pooled_hi);
  EXPECT_NE(a.mean_lo, other.mean_lo);
  EXPECT_LE(a.mean_lo, a.mean_pct);
  EXPECT_GE(a.mean_hi, a.mean_pct);
  EXPECT_LE(a.pooled_lo, a.pooled_pct);
  EXPECT_GE(a.pooled_hi, a.pooled_pct);
  // The same change everywhere: no spread to resample.
  const ChangeStats flat = change_stats({110, 220, 330}, {100, 200, 300}, true, {200, 1});
  EXPECT_NEAR(flat.mean_lo, 10.0, 1e-9);
  EXPECT_NEAR(flat.mean_hi, 10.0, 1e-9);
  EXPECT_EQ(flat.share_improved, 0.0);
}

TEST(ReportStatistics, MedianAndQuantiles) {
  EXPECT_EQ(median({3, 1, 2}), 2.0);
  EXPECT_EQ(median({4, 1, 3, 2}), 2.5);
  EXPECT_EQ(quantile({0, 10}, 0.25), 2.5);
  EXPECT_TRUE(std::isnan(change_stats({}, {}, true).mean_pct));
}

TEST(ReportTable, CellsCarryBothFormsAndThePapersNumbers) {
  PaperTable paper;
  paper.cells[{"nominal", 0.2, "co2"}] = 13.13;
  std::vector<MethodResults> methods = {{"mtl", std::nullopt, "no results file x/paper-mtl.csv"},
                                        {"nominal", paired(), ""}};
  const Table1 t = build_table1("all", "neuralmoves", methods, {}, paper, {200, 1});
  const Cell* co2 = nullptr;
  for (const auto& c : t.cells) {
    if (c.method == "nominal" && c.penetration == 0.2 && c.metric == "co2") co2 = &c;
  }
  ASSERT_NE(co2, nullptr);
  EXPECT_NEAR(co2->stats.pooled_pct, -2.5, 1e-12);
  ASSERT_TRUE(co2->paper_pct.has_value());
  EXPECT_EQ(*co2->paper_pct, 13.13);
  const std::string md = table1_markdown(t);
  EXPECT_NE(md.find("-6.67 % (pooled -2.50 %)"), std::string::npos) << md;
  EXPECT_NE(md.find("not evaluated — no results file x/paper-mtl.csv"), std::string::npos);
  EXPECT_NE(md.find("| Nominal policy, IntersectionZoo rule | +0.00 % (pooled +2.50 %) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| per-scenario mean [95 % CI] |"), std::string::npos);
  EXPECT_EQ(table1_markdown(t, false).find("| per-scenario mean [95 % CI] |"), std::string::npos);
  const std::string csv = table1_csv_rows(t);
  EXPECT_NE(csv.find("all,neuralmoves,mtl,0.2,co2,not_evaluated"), std::string::npos) << csv;
}

TEST(ReportResidual, MrtlAgainstTheNominalControllerByHand) {
  // MRTL against the nominal controller at 20 %: s1 81 vs 90 (−10 %), s2 220 vs 220 (0 %), s3 88
  // vs 80 (+10 %, the test split); nothing at 100 %.
  const std::vector<Row> mrtl = {
      {"s1", 0.2, 81, 11, 1000}, {"s2", 0.2, 220, 9, 1100}, {"s3", 0.2, 88, 5.5, 450, "test"}};
  const auto pairs =
      pair_with_baseline(read_results(write_results("mrtl.csv", "mrtl", mrtl)),
                         read_results(write_results("nominal.csv", "nominal", kNominal)));
  const auto rows = residual_rows("all", pairs, {}, {200, 1});
  ASSERT_EQ(rows.size(), 6u);  // CO2, speed, throughput at 20 % and 100 %
  EXPECT_EQ(rows[0].metric, Metric::co2);
  EXPECT_EQ(rows[0].stats.n, 3u);
  EXPECT_NEAR(rows[0].stats.mean_pct, 0.0, 1e-12);
  EXPECT_NEAR(rows[0].stats.pooled_pct, 100.0 * (389.0 - 390.0) / 390.0, 1e-12);
  EXPECT_NEAR(rows[0].stats.share_improved, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(rows[1].stats.mean_pct, 10.0 / 3.0, 1e-12);  // speed: s3 5.5 vs 5
  EXPECT_EQ(rows[3].stats.n, 0u);

  const auto test = residual_rows(
      "test", pairs, [](const Paired& p) { return p.method.row.split == "test"; }, {200, 1});
  EXPECT_EQ(test[0].stats.n, 1u);
  EXPECT_NEAR(test[0].stats.mean_pct, 10.0, 1e-12);
  const std::string md = residual_markdown(test);
  EXPECT_NE(md.find("| test | 20 % | 1 | +10.00 % [+10.00 %, +10.00 %] | +10.00 % | 0.0 % |"),
            std::string::npos)
      << md;
  EXPECT_NE(residual_csv(rows).find("all,0.2,co2,3,0,"), std::string::npos) << residual_csv(rows);
}

using eco::test::error_of;

TEST(ReportInput, RefusesMissingColumns) {
  const auto file =
      write_results("short.csv", "idm", {},
                    "scenario_id,approach_id,method,penetration,seed,split,co2_g_per_veh,wall_s\n");
  const std::string e = error_of([&] { read_results(file); });
  EXPECT_NE(e.find("short.csv"), std::string::npos) << e;
  EXPECT_NE(e.find("missing column(s) left_turn"), std::string::npos) << e;
  EXPECT_NE(e.find("throughput_veh_h"), std::string::npos) << e;
}

TEST(ReportInput, RefusesBadCellsWithTheirLine) {
  const auto file = write_results("bad.csv", "idm", {{"s1", 0.2, 100, 10, 1000}});
  std::string text;
  {
    std::ifstream in(file);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  text.replace(text.find(",1000,"), 6, ",lots,");
  std::ofstream(file) << text;
  const std::string e = error_of([&] { read_results(file); });
  EXPECT_NE(e.find("bad.csv:2: column 'throughput_veh_h': 'lots'"), std::string::npos) << e;
}

TEST(ReportInput, RefusesMismatchedScenarioSets) {
  const auto idm = read_results(write_results("idm2.csv", "idm", kIdm));
  auto fewer = kNominal;
  fewer.pop_back();
  fewer.push_back({"s9", 0.2, 1, 1, 1});
  const auto method = read_results(write_results("nominal2.csv", "nominal", fewer));
  const std::string e = error_of([&] { pair_with_baseline(method, idm); });
  EXPECT_NE(e.find("cover different scenarios"), std::string::npos) << e;
  EXPECT_NE(e.find("1 only in the first (s9)"), std::string::npos) << e;
  EXPECT_NE(e.find("1 only in the second (s3)"), std::string::npos) << e;
  // A sweep on part of the suite is fine, as long as IDM has all of its scenarios.
  fewer.pop_back();
  const auto part = read_results(write_results("nominal3.csv", "nominal", fewer));
  EXPECT_EQ(pair_with_baseline(part, idm, true).size(), 2u);
  EXPECT_NE(error_of([&] { pair_with_baseline(method, idm, true); }).find("s9"), std::string::npos);
}

TEST(ReportInput, RefusesTwoMethodsInOneFile) {
  const auto file = write_results("mixed.csv", "idm", kIdm);
  std::ofstream(file, std::ios::app)
      << "s4,s4,nominal,0.2,0,train,100,700,12,1,25,25,none,1,2,3,4,50,0,0,0,0,0,0.5\n";
  EXPECT_NE(error_of([&] { read_results(file); }).find("one method per results file"),
            std::string::npos);
}

TEST(ReportSafety, SumsTheCountsOfEveryEpisodePerPenetration) {
  std::vector<Row> rows = {{"s1", 0.2, 100, 10, 1000, "train", 2, 5, 0, 7, 4},
                           {"s2", 0.2, 100, 10, 1000, "train", 0, 1, 1, 3, 1},
                           {"s3", 1.0, 100, 10, 1000, "train", 0, 0, 0, 0, 0}};
  const auto file = read_results(write_results("safety.csv", "mrtl", rows));
  const auto table = safety_rows("paper", {{"MRTL", &file}});
  ASSERT_EQ(table.size(), 2u);
  EXPECT_EQ(table[0].penetration, 0.2);
  EXPECT_EQ(table[0].episodes, 2u);
  EXPECT_EQ(table[0].collisions, 2);
  EXPECT_EQ(table[0].episodes_with_collisions, 1u);
  EXPECT_EQ(table[0].emergency_brakes, 6);
  EXPECT_EQ(table[0].av_emergency_brakes, 5);
  EXPECT_EQ(table[0].red_light_violations, 1);
  EXPECT_EQ(table[0].limited_commands, 10);
  EXPECT_EQ(table[1].episodes, 1u);
  EXPECT_EQ(table[1].collisions, 0);
  const std::string md = safety_markdown(table);
  EXPECT_NE(md.find("| MRTL | 20 % | 2 | 2 | 1 | 6 | 5 | 1 | 10 |"), std::string::npos) << md;
  EXPECT_NE(safety_csv(table).find("paper,MRTL,1,1,0,0,0,0,0,0\n"), std::string::npos);
}

TEST(ReportInput, RefusesACountThatIsNoCount) {
  std::vector<Row> rows = {{"s1", 0.2, 100, 10, 1000, "train", -1}};
  const auto file = write_results("negative.csv", "idm", rows);
  const std::string e = error_of([&] { read_results(file); });
  EXPECT_NE(e.find("negative.csv:2: column collisions holds -1, not a count"), std::string::npos)
      << e;
  rows[0].collisions = 0;
  rows[0].limited_commands = 7;
  const auto huge = write_results("huge.csv", "idm", rows);
  std::string text;
  {
    std::ifstream in(huge);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  text.replace(text.find(",7,0.5"), 6, ",1e30,0.5");  // beyond any long: refused, never cast
  std::ofstream(huge) << text;
  EXPECT_NE(error_of([&] { read_results(huge); }).find("column limited_commands holds"),
            std::string::npos);
}

TEST(ReportInput, RefusesAFileNamedForAnotherMethod) {
  const auto file = write_results("mrtl.csv", "nominal", {{"s1", 0.2, 100, 10, 1000}});
  EXPECT_EQ(read_results(file, "nominal").method, "nominal");
  const std::string e = error_of([&] { read_results(file, "mrtl"); });
  EXPECT_NE(e.find("mrtl.csv: holds method 'nominal' but is named for 'mrtl'"), std::string::npos)
      << e;
}

}  // namespace
}  // namespace eco::report
