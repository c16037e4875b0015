#pragma once
// How the report writes numbers and Markdown tables: one way for every table it makes.
#include <string>
#include <vector>

#include "report/statistics.hpp"

namespace eco::report {

std::string csv_number(double x);         // shortest exact form; "nan" when not finite
std::string fixed(double x, int digits);  // printf's %.*f
std::string general(double x);            // printf's %g
std::string pct(double x);                // "+1.23 %"; "–" when not finite

// A change against a baseline as CSV cells, one per column of kChangeCsvColumns: the report's
// CSV files write its statistics in this one order.
inline constexpr const char* kChangeCsvColumns =
    "scenarios,mean_pct,mean_lo_pct,mean_hi_pct,pooled_pct,pooled_lo_pct,pooled_hi_pct,"
    "median_pct,share_improved";
std::vector<std::string> change_csv_cells(const ChangeStats& change);

// A Markdown table's header line with its separator, and one row of it; an empty cell is
// written "| |".
std::string markdown_header(const std::vector<std::string>& columns);
std::string markdown_row(const std::vector<std::string>& cells);

}  // namespace eco::report
