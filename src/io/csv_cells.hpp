#pragma once
//! CSV input for the data-log readers (data_log.cpp, joint_log.cpp): a line's cells and a
//! cell's number. Private to the library.

#include <string>
#include <vector>

namespace robotune {

//! The cells of one line split at commas, each trimmed of spaces, tabs and a carriage
//! return; a trailing comma gives a last empty cell. A cell in double quotes (RFC 4180, as
//! spreadsheets and R write headers) is its text without them, commas included, "" standing
//! for one quote; a cell cannot span lines.
std::vector<std::string> split_csv_line(const std::string& line);
//! The cell as a finite decimal number; false for an empty cell, trailing text, NaN, Inf or
//! a hexadecimal float (strtod reads `0x1p-3`, which no logger writes: a corrupt cell).
bool parse_finite_cell(const std::string& text, double* value);

}  // namespace robotune
