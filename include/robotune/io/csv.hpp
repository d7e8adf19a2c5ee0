#pragma once
//! CSV output: a header row and rows of numbers at full precision, written atomically.

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "robotune/types.hpp"

namespace robotune {

//! A text field for CSV (RFC 4180): quoted, with quotes doubled, when it holds a comma, a
//! quote, a line break or leading/trailing space; unchanged otherwise.
std::string csv_field(const std::string& text);

//! Column names "prefix1".."prefixN".
std::vector<std::string> numbered_columns(const std::string& prefix, int n);

//! Writes a CSV file atomically; `rows` is called with a row writer until it returns.
class CsvWriter {
 public:
  explicit CsvWriter(std::ostream& out) : out_(out) {}
  void header(const std::vector<std::string>& names);
  CsvWriter& operator<<(double v);
  template <typename Derived>
  CsvWriter& operator<<(const Eigen::MatrixBase<Derived>& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) *this << static_cast<double>(v(i));
    return *this;
  }
  void end_row();

 private:
  std::ostream& out_;
  bool first_ = true;
};

void write_csv(const std::string& path, const std::vector<std::string>& header,
               const std::function<void(CsvWriter&)>& rows);

}  // namespace robotune
