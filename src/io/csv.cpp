#include "robotune/io/csv.hpp"

#include "robotune/io/atomic_file.hpp"
#include "io/csv_cells.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace robotune {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  const std::size_t n = line.size();
  if (n == 0) return out;
  auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  auto trim_end = [&](std::string s) {
    while (!s.empty() && blank(s.back())) s.pop_back();
    return s;
  };
  auto up_to_comma = [&](std::size_t& i) {  // the text from i to the next comma; i at the comma
    const std::size_t comma = std::min(line.find(',', i), n);
    std::string text = line.substr(i, comma - i);
    i = comma;
    return text;
  };
  std::size_t i = 0;
  while (true) {
    while (i < n && blank(line[i])) ++i;
    if (i < n && line[i] == '"') {
      // A quoted cell (RFC 4180): commas and blanks inside are text, "" is one quote. Text
      // after the closing quote (malformed) stays in the cell; a cell without its closing
      // quote keeps the rest of the line, quote and all.
      std::string cell;
      std::size_t j = i + 1;
      bool closed = false;
      for (; j < n; ++j) {
        if (line[j] != '"') {
          cell += line[j];
        } else if (j + 1 < n && line[j + 1] == '"') {
          cell += '"';
          ++j;
        } else {
          closed = true;
          break;
        }
      }
      if (closed) {
        i = j + 1;
        out.push_back(cell + trim_end(up_to_comma(i)));
      } else {
        out.push_back(trim_end(line.substr(i)));
        i = n;
      }
    } else {
      out.push_back(trim_end(up_to_comma(i)));
    }
    if (i >= n) break;
    ++i;  // past the comma
  }
  return out;
}

bool parse_finite_cell(const std::string& text, double* value) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) return false;
  if (text.find_first_of("xX") != std::string::npos) return false;  // a hexadecimal float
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
