#include "common.hpp"
#include "threads_option.hpp"

#include <cmath>
#include <iostream>
#include <sstream>
#include <unistd.h>

#include "robotune/error.hpp"
#include "robotune/tuning/evaluation_threads.hpp"
#include "io/yaml_reader.hpp"
#include "robotune/problem/load_problem.hpp"

namespace robotune::cli {

Problem load_problem_option(const std::string& path, bool accepts_robot_file) {
  Problem p = path.empty() ? seed_problem() : load_problem(path);
  if (!accepts_robot_file) require_scara_robot(p);  // commands not yet carried onto chains
  return p;
}

std::vector<std::string> split_option_list(const std::string& option, const std::string& text) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t end = text.find(',', begin);
    std::string item = text.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    const auto b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    item = b == std::string::npos ? "" : item.substr(b, e - b + 1);
    if (item.empty())
      throw Error(option + " '" + text + "': item " + std::to_string(out.size() + 1) +
                  " is empty (a list is comma-separated values, without empty items)");
    out.push_back(item);
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  return out;
}

Vec4 parse_vec4(const std::string& option, const std::string& text, bool allow_scalar) {
  std::vector<double> values;
  for (const std::string& item : split_option_list(option, text)) {
    double v = 0.0;
    if (!parse_number(item, v) || !std::isfinite(v))
      throw Error(option + " " + text + ": '" + item + "' is not a finite number");
    values.push_back(v);
  }
  if (allow_scalar && values.size() == 1) return Vec4::Constant(values[0]);
  if (values.size() != 4)
    throw Error(option + " " + text + ": expected 4 comma-separated numbers" +
                (allow_scalar ? " (or one for all joints)" : "") + ", got " +
                std::to_string(values.size()));
  return Vec4(values[0], values[1], values[2], values[3]);
}

CLI::Validator finite_number(double lower, bool strict) {
  return CLI::Validator(
      [lower, strict](std::string& text) -> std::string {
        double v = 0.0;
        if (!parse_number(text, v) || !std::isfinite(v)) return "'" + text + "' is not a finite number";
        if (strict ? !(v > lower) : !(v >= lower)) {
          std::ostringstream s;
          s << text << " must be " << (strict ? "> " : ">= ") << lower;
          return s.str();
        }
        return "";
      },
      strict ? "NUMBER > " + std::to_string(lower) : "NUMBER");
}

nlohmann::json to_json(const Vec4& v) { return {v(0), v(1), v(2), v(3)}; }

namespace {
// Objects one key a line; arrays of numbers (vectors, matrix rows) on one line.
void write_json(std::ostream& out, const nlohmann::json& j, int indent) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  const std::string inner(static_cast<std::size_t>(indent + 2), ' ');
  if (j.is_object() && !j.empty()) {
    out << "{\n";
    std::size_t k = 0;
    for (auto it = j.begin(); it != j.end(); ++it, ++k) {
      out << inner << nlohmann::json(it.key()).dump() << ": ";
      write_json(out, it.value(), indent + 2);
      out << (k + 1 < j.size() ? ",\n" : "\n");
    }
    out << pad << "}";
  } else if (j.is_array() && !j.empty() && !j.front().is_primitive()) {
    out << "[\n";
    for (std::size_t k = 0; k < j.size(); ++k) {
      out << inner;
      write_json(out, j[k], indent + 2);
      out << (k + 1 < j.size() ? ",\n" : "\n");
    }
    out << pad << "]";
  } else {
    out << j.dump();
  }
}
}  // namespace

namespace {
void non_finite_paths(const nlohmann::json& j, const std::string& path, std::vector<std::string>& out) {
  if (j.is_number_float() && !std::isfinite(j.get<double>())) out.push_back(path.empty() ? "." : path);
  else if (j.is_object())
    for (auto it = j.begin(); it != j.end(); ++it)
      non_finite_paths(it.value(), path.empty() ? it.key() : path + "." + it.key(), out);
  else if (j.is_array())
    for (std::size_t k = 0; k < j.size(); ++k)
      non_finite_paths(j[k], path + "[" + std::to_string(k) + "]", out);
}
}  // namespace

void print_json(const nlohmann::json& j) {
  write_json(std::cout, j, 0);
  std::cout << std::endl;
  require_finite_json(j);
}

void require_finite_json(const nlohmann::json& j) {
  // JSON has no NaN or Inf (they print as null): a result that holds one is a failure.
  std::vector<std::string> bad;
  non_finite_paths(j, "", bad);
  if (!bad.empty()) {
    std::string list;
    for (std::size_t k = 0; k < bad.size() && k < 8; ++k) list += (k ? ", " : "") + bad[k];
    if (bad.size() > 8) list += ", … (" + std::to_string(bad.size()) + " in all)";
    throw NumericalFailure("non-finite values in the result (printed as null): " + list);
  }
}

bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

void add_threads_option(CLI::App* sub) {
  sub->add_option_function<int>(
         "--threads", [](const int& n) { set_evaluation_threads(n); },
         "threads of one cost evaluation (its scenarios, on the SCARA's problems and on robot\n"
         "files'; the cost is the same for any N); default one per core")
      ->check(finite_number(1.0));
}

}  // namespace robotune::cli
