#include "report/format.hpp"

#include <cmath>
#include <cstdio>

#include "common/csv.hpp"

namespace eco::report {

std::string csv_number(double x) { return std::isfinite(x) ? csv::format_number(x) : "nan"; }

std::vector<std::string> change_csv_cells(const ChangeStats& s) {
  return {std::to_string(s.n),     csv_number(s.mean_pct),   csv_number(s.mean_lo),
          csv_number(s.mean_hi),   csv_number(s.pooled_pct), csv_number(s.pooled_lo),
          csv_number(s.pooled_hi), csv_number(s.median_pct), csv_number(s.share_improved)};
}

std::string fixed(double x, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, x);
  return b;
}

std::string general(double x) {
  char b[64];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
}

std::string pct(double x) {
  if (!std::isfinite(x)) return "–";
  char b[64];
  std::snprintf(b, sizeof b, "%+.2f %%", x);
  return b;
}

std::string markdown_row(const std::vector<std::string>& cells) {
  std::string out = "|";
  for (const auto& c : cells) out += c.empty() ? " |" : " " + c + " |";
  return out + "\n";
}

std::string markdown_header(const std::vector<std::string>& columns) {
  return markdown_row(columns) + markdown_row(std::vector<std::string>(columns.size(), "---"));
}

}  // namespace eco::report
