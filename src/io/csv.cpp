#include "robotune/io/csv.hpp"

#include "robotune/io/atomic_file.hpp"
#include "io/csv_cells.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace robotune {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    const auto b = cell.find_first_not_of(" \t\r"), e = cell.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

bool parse_finite_cell(const std::string& text, double* value) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

std::string csv_field(const std::string& text) {
  const bool quote = text.find_first_of(",\"\r\n") != std::string::npos ||
                     (!text.empty() && (text.front() == ' ' || text.back() == ' '));
  if (!quote) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::vector<std::string> numbered_columns(const std::string& prefix, int n) {
  std::vector<std::string> out;
  for (int i = 1; i <= n; ++i) out.push_back(prefix + std::to_string(i));
  return out;
}

void CsvWriter::header(const std::vector<std::string>& names) {
  for (std::size_t i = 0; i < names.size(); ++i) out_ << (i ? "," : "") << csv_field(names[i]);
  out_ << "\n";
}

CsvWriter& CsvWriter::operator<<(double v) {
  if (!first_) out_ << ",";
  out_ << v;
  first_ = false;
  return *this;
}

void CsvWriter::end_row() {
  out_ << "\n";
  first_ = true;
}

void write_csv(const std::string& path, const std::vector<std::string>& header,
               const std::function<void(CsvWriter&)>& rows) {
  write_file_atomically(path, [&](std::ostream& out) {
    CsvWriter w(out);
    w.header(header);
    rows(w);
  });
}

}  // namespace robotune
