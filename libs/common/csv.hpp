#pragma once
// Minimal RFC 4180 CSV: the catalog, result tables and driving cycles are all plain CSV files with
// a header row.
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace eco::csv {

class CsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A table read from a CSV file: the header and the rows, each row as long as the header.
class Table {
 public:
  Table(std::string source, std::vector<std::string> header,
        std::vector<std::vector<std::string>> rows);

  const std::vector<std::string>& header() const { return header_; }
  std::size_t size() const { return rows_.size(); }
  bool has_column(const std::string& name) const { return index_.contains(name); }
  // Column index; throws naming the file and the missing column.
  std::size_t column(const std::string& name) const;
  const std::string& cell(std::size_t row, std::size_t col) const { return rows_[row][col]; }
  const std::string& cell(std::size_t row, const std::string& name) const {
    return rows_[row][column(name)];
  }
  // The cell parsed as a finite number; throws naming file, line and column otherwise.
  double number(std::size_t row, std::size_t col) const;
  double number(std::size_t row, const std::string& name) const {
    return number(row, column(name));
  }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
  std::map<std::string, std::size_t> index_;
};

Table read_file(const std::filesystem::path& file);
Table parse(const std::string& text, const std::string& source);

// Quotes a field only where CSV requires it.
std::string escape(const std::string& field);
std::string join_row(const std::vector<std::string>& fields);
// Shortest text that reads back to exactly the same double ("%.17g" trimmed by std::to_chars).
std::string format_number(double x);

}  // namespace eco::csv
