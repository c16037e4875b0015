#include <gtest/gtest.h>

#include <filesystem>

#include "common/csv.hpp"
#include "common/files.hpp"
#include "common/process.hpp"
#include "common/rng.hpp"

namespace eco {
namespace {

TEST(Rng, SameSeedSameSequence) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const double x = a.uniform01();
    EXPECT_EQ(x, b.uniform01());
    EXPECT_NE(x, c.uniform01());
  }
}

TEST(Rng, KnownFirstDrawIsPlatformIndependent) {
  // mt19937_64's output sequence is fixed by the C++ standard (its first output for the default
  // seed 5489 is 14514284786278117030) and the uniform draw keeps its top 53 bits.
  Rng rng(5489);
  EXPECT_EQ(rng.uniform01(), static_cast<double>(14514284786278117030ULL >> 11) * 0x1.0p-53);
}

TEST(Rng, DrawsStayInRange) {
  Rng rng(7);
  for (int i = 0; i < 10000; ++i) {
    const long k = rng.uniform_int(1, 3);
    EXPECT_GE(k, 1);
    EXPECT_LE(k, 3);
    EXPECT_GT(rng.exponential(2.0), 0.0);
  }
}

TEST(Rng, ExponentialHasTheRequestedMean) {
  Rng rng(11);
  double sum = 0.0;
  constexpr int n = 200000;
  for (int i = 0; i < n; ++i) sum += rng.exponential(0.25);
  EXPECT_NEAR(sum / n, 4.0, 0.05);
}

TEST(Rng, DerivedSeedsDifferByLabelAndIndex) {
  EXPECT_NE(derive_seed(1, "a", 0), derive_seed(1, "b", 0));
  EXPECT_NE(derive_seed(1, "a", 0), derive_seed(1, "a", 1));
  EXPECT_NE(derive_seed(1, "a", 0), derive_seed(2, "a", 0));
  EXPECT_EQ(derive_seed(1, "a", 3), derive_seed(1, "a", 3));
}

TEST(Csv, ParsesQuotedFieldsAndChecksWidth) {
  const auto t = csv::parse("a,b\n1,\"x,\"\"y\"\"\"\n", "mem");
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t.cell(0, "b"), "x,\"y\"");
  EXPECT_EQ(t.number(0, "a"), 1.0);
  EXPECT_THROW(csv::parse("a,b\n1\n", "mem"), csv::CsvError);
  EXPECT_THROW(t.column("c"), csv::CsvError);
}

TEST(Csv, RejectsNonNumbersWithLocation) {
  const auto t = csv::parse("a\nnan\n", "f.csv");
  try {
    t.number(0, "a");
    FAIL();
  } catch (const csv::CsvError& e) {
    EXPECT_NE(std::string(e.what()).find("f.csv:2"), std::string::npos);
  }
}

TEST(Csv, EscapeRoundTrips) {
  const std::vector<std::string> fields = {"plain", "with,comma", "with\"quote"};
  const auto t = csv::parse("h1,h2,h3\n" + csv::join_row(fields) + "\n", "mem");
  for (std::size_t i = 0; i < fields.size(); ++i) EXPECT_EQ(t.cell(0, i), fields[i]);
  EXPECT_EQ(std::stod(csv::format_number(0.1 + 0.2)), 0.1 + 0.2);
}

TEST(Files, AtomicWriteReplacesWholeFile) {
  const auto dir = std::filesystem::temp_directory_path() / "eco_common_test";
  std::filesystem::create_directories(dir);
  const auto file = dir / "x.txt";
  write_file_atomically(file, "first");
  write_file_atomically(file, "second");
  EXPECT_EQ(read_text_file(file), "second");
  EXPECT_FALSE(std::filesystem::exists(staging_path(file)));
  std::filesystem::remove_all(dir);
}

TEST(Process, CapturesOutputAndExitCode) {
  const auto ok = run_process({"sh", "-c", "echo hello; exit 3"});
  EXPECT_EQ(ok.exit_code, 3);
  EXPECT_EQ(ok.output, "hello\n");
  EXPECT_EQ(run_process({"/nonexistent/program"}).exit_code, -1);
}

}  // namespace
}  // namespace eco
