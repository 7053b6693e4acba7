// A small CSV reader for the data files the simulator loads (RDS, mile markers, leader
// profiles): header names, quoted fields, and errors that name the file and line.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace middleway_sim {

class CsvTable {
 public:
  // Throws std::runtime_error ("<path>: cannot open", "<path>: empty file").
  static CsvTable read(const std::string& path);
  static CsvTable parse(const std::string& text, const std::string& name);

  const std::string& name() const { return name_; }
  const std::vector<std::string>& header() const { return header_; }
  size_t rows() const { return rows_.size(); }
  // Column index of a header name; throws "<path>: no column 'x' (have: ...)".
  size_t column(const std::string& name) const;
  bool has_column(const std::string& name) const;
  const std::string& cell(size_t row, size_t col) const { return rows_[row][col]; }
  // The 1-based line number of a row in the file, for error messages.
  size_t line_of(size_t row) const { return lines_[row]; }
  // Parses a cell as a number; empty or non-numeric gives NaN when allow_empty, else throws
  // "<path>:<line>: column 'x': not a number: '...'".
  // An infinite value ("inf") is refused unless allow_empty; "1e999" is not a number.
  double number(size_t row, size_t col, bool allow_empty = false) const;
  // A whole number in [lo, hi]; throws naming the file, line and column otherwise.
  int integer(size_t row, size_t col, int lo, int hi) const;

 private:
  std::string name_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
  std::vector<size_t> lines_;
};

}  // namespace middleway_sim
