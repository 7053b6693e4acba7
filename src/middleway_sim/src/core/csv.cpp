#include "middleway_sim/core/csv.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace middleway_sim {
namespace {

std::vector<std::string> split_line(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.push_back(field);
      field.clear();
    } else if (c != '\r') {
      field.push_back(c);
    }
  }
  out.push_back(field);
  for (auto& f : out) {  // trim spaces
    size_t b = f.find_first_not_of(" \t"), e = f.find_last_not_of(" \t");
    f = (b == std::string::npos) ? std::string() : f.substr(b, e - b + 1);
  }
  return out;
}

}  // namespace

CsvTable CsvTable::read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path);
}

CsvTable CsvTable::parse(const std::string& text, const std::string& name) {
  CsvTable t;
  t.name_ = name;
  std::istringstream in(text);
  std::string line;
  size_t lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (line[line.find_first_not_of(" \t")] == '#') continue;  // comment lines
    auto fields = split_line(line);
    if (t.header_.empty()) {
      t.header_ = fields;
      continue;
    }
    if (fields.size() != t.header_.size()) {
      throw std::runtime_error(name + ":" + std::to_string(lineno) + ": " +
                               std::to_string(fields.size()) + " fields, header has " +
                               std::to_string(t.header_.size()));
    }
    t.rows_.push_back(std::move(fields));
    t.lines_.push_back(lineno);
  }
  if (t.header_.empty()) throw std::runtime_error(name + ": empty file");
  return t;
}

bool CsvTable::has_column(const std::string& n) const {
  for (const auto& h : header_) if (h == n) return true;
  return false;
}

size_t CsvTable::column(const std::string& n) const {
  for (size_t i = 0; i < header_.size(); ++i) if (header_[i] == n) return i;
  std::string have;
  for (const auto& h : header_) have += (have.empty() ? "" : ",") + h;
  throw std::runtime_error(name_ + ": no column '" + n + "' (have: " + have + ")");
}

int CsvTable::integer(size_t row, size_t col, int lo, int hi) const {
  const double v = number(row, col);
  if (v != std::floor(v) || v < lo || v > hi) {
    throw std::runtime_error(name_ + ":" + std::to_string(lines_[row]) + ": column '" + header_[col] +
                             "': must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                             "], not '" + rows_[row][col] + "'");
  }
  return static_cast<int>(v);
}

double CsvTable::number(size_t row, size_t col, bool allow_empty) const {
  const std::string& s = rows_[row][col];
  const std::string where = name_ + ":" + std::to_string(lines_[row]) + ": column '" +
                            header_[col] + "': ";
  if (s.empty() || s == "nan" || s == "NaN") {
    if (allow_empty) return std::numeric_limits<double>::quiet_NaN();
    throw std::runtime_error(where + (s.empty() ? std::string("empty") : "not a number: '" + s + "'"));
  }
  size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size()) throw std::runtime_error(where + "not a number: '" + s + "'");
  if (std::isnan(v)) {  // "-nan", "nan(...)": missing as "nan" is
    if (allow_empty) return v;
    throw std::runtime_error(where + "empty");
  }
  // Infinite: refused where a value is required; where one may be missing, the reader's own
  // cleaning rule decides (the RDS field's "> 100 mph is missing").
  if (!std::isfinite(v) && !allow_empty) throw std::runtime_error(where + "not a finite number: '" + s + "'");
  return v;
}

}  // namespace middleway_sim
