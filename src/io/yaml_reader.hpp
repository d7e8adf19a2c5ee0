#pragma once
//! Checked access to a YAML document: typed reads whose errors name the file, line, key
//! and value, and unknown-key detection with a did-you-mean suggestion.

#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "robotune/choice.hpp"
#include "robotune/error.hpp"
#include "robotune/types.hpp"

namespace robotune {

//! Parses a number or an arithmetic expression of numbers and `pi` (`-pi/2`, `2*pi`).
bool parse_number(const std::string& text, double& value);

//! Levenshtein edit distance, for did-you-mean suggestions.
std::size_t edit_distance(const std::string& a, const std::string& b);
//! The closest of `candidates` to `word`, or "" when none is close.
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);

//! Runs `f`, turning any yaml-cpp exception it lets through into a robotune::Error that
//! names the file and the line.
template <class F>
auto with_yaml_errors(const std::string& file, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const YAML::Exception& e) {
    throw Error(file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                ": malformed YAML: " + e.msg);
  }
}

//! The deepest flow nesting ([…], {…}) a YAML file may have.
inline constexpr int kMaxYamlNesting = 64;

//! Where the nodes of a tree merged from several files (`extends:`) come from: the parsed
//! tree of each file, and for each map built by the merge the file's map it stands for.
//! Only searched when an error is reported.
struct YamlOrigins {
  std::vector<std::pair<std::string, YAML::Node>> files;
  std::vector<std::pair<YAML::Node, YAML::Node>> merged;  //!< (built map, its overriding map)
};

//! Parses one YAML document: NUL bytes, flow nesting deeper than kMaxYamlNesting, a second
//! document and duplicate keys at any level are errors naming the file and line.
YAML::Node parse_yaml_document(const std::string& text, const std::string& file);

//! A YAML mapping node with its dotted key path, for error messages.
class YamlReader {
 public:
  YamlReader(YAML::Node node, std::string file, std::string path = "",
             std::shared_ptr<const YamlOrigins> origins = nullptr);

  //! Parses text; syntax errors name file and line.
  static YamlReader parse(const std::string& text, const std::string& file);

  bool has(const std::string& key) const;
  //! Rejects keys not in `allowed`, suggesting the closest allowed key.
  void check_keys(const std::vector<std::string>& allowed) const;
  //! Fails unless this node is a mapping.
  void require_map() const;

  YamlReader child(const std::string& key) const;
  double number(const std::string& key) const;
  double number_or(const std::string& key, double fallback) const;
  int integer_or(const std::string& key, int fallback) const;
  bool boolean_or(const std::string& key, bool fallback) const;
  std::string string_or(const std::string& key, const std::string& fallback) const;
  //! A string that must be one of `choices`.
  std::string choice_or(const std::string& key, const std::string& fallback,
                        const std::vector<std::string>& choices) const;
  //! A closed set's choice (robotune/choice.hpp), written as its name.
  template <class E>
  E choice_or(const std::string& key, E fallback) const {
    return *find_choice<E>(choice_or(key, choice_name(fallback), choice_names<E>()));
  }
  //! A list of numbers; `size` > 0 requires exactly that many.
  std::vector<double> numbers(const std::string& key, std::size_t size = 0) const;
  //! A 4-vector, written as one number (all components) or a list of 4.
  Vector<double, 4> vec4_or(const std::string& key, const Vector<double, 4>& fallback) const;

  //! n values, written as one number (all of them) or a list of n; a list of another length
  //! is an error naming the count given, n and `what` n counts (e.g. "joints of ur5.yaml").
  Eigen::VectorXd vector_or(const std::string& key, int n, double fallback, const std::string& what) const;

  //! Fails with "file:line:col: path.key = value: what".
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  //! Requires lo ≤ value (lower) or value ≤ hi.
  void require_min(const std::string& key, double value, double lo, bool strict) const;

  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }
  std::string key_path(const std::string& key) const;
  std::vector<YamlReader> sequence(const std::string& key) const;

 private:
  std::string location(const YAML::Node& n) const;
  double to_number(const YAML::Node& n, const std::string& key) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::shared_ptr<const YamlOrigins> origins_;
};

}  // namespace robotune
