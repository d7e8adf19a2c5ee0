#include "io/yaml_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "robotune/types.hpp"
#include "robotune/error.hpp"

namespace robotune {
namespace {

// A tiny arithmetic parser so that limits can be written as `-pi/2` or `2*pi`:
//   expr := term (('+'|'-') term)*;  term := factor (('*'|'/') factor)*;
//   factor := ('+'|'-') factor | number | 'pi' | '(' expr ')'
class Arithmetic {
 public:
  explicit Arithmetic(const std::string& s) : s_(s) {}
  bool parse(double& out) {
    if (!expr(out)) return false;
    skip();
    return i_ == s_.size();
  }

 private:
  void skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool expr(double& v) {
    if (!term(v)) return false;
    for (;;) {
      skip();
      if (i_ >= s_.size() || (s_[i_] != '+' && s_[i_] != '-')) return true;
      const char op = s_[i_++];
      double r;
      if (!term(r)) return false;
      v = op == '+' ? v + r : v - r;
    }
  }
  bool term(double& v) {
    if (!factor(v)) return false;
    for (;;) {
      skip();
      if (i_ >= s_.size() || (s_[i_] != '*' && s_[i_] != '/')) return true;
      const char op = s_[i_++];
      double r;
      if (!factor(r)) return false;
      v = op == '*' ? v * r : v / r;
    }
  }
  bool factor(double& v) {
    skip();
    if (i_ >= s_.size()) return false;
    if (++depth_ > kMaxDepth) return false;  // no stack exhaustion on "((((…" or "----…"
    struct Leave {
      int& d;
      ~Leave() { --d; }
    } leave{depth_};
    if (s_[i_] == '-' || s_[i_] == '+') {
      const bool neg = s_[i_++] == '-';
      if (!factor(v)) return false;
      if (neg) v = -v;
      return true;
    }
    if (s_[i_] == '(') {
      ++i_;
      if (!expr(v)) return false;
      skip();
      if (i_ >= s_.size() || s_[i_] != ')') return false;
      ++i_;
      return true;
    }
    if (s_.compare(i_, 2, "pi") == 0) {
      i_ += 2;
      v = kPi;
      return true;
    }
    const char* begin = s_.c_str() + i_;
    if (!std::isdigit(static_cast<unsigned char>(*begin)) && *begin != '.') return false;
    char* end = nullptr;
    v = std::strtod(begin, &end);
    if (end == begin) return false;
    i_ += static_cast<std::size_t>(end - begin);
    return true;
  }

  static constexpr int kMaxDepth = 64;
  const std::string& s_;
  std::size_t i_ = 0;
  int depth_ = 0;
};

}  // namespace

bool parse_number(const std::string& text, double& value) {
  Arithmetic parser(text);
  return parser.parse(value);
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string closest_match(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

YamlReader::YamlReader(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

YamlReader YamlReader::parse(const std::string& text, const std::string& file) {
  if (text.find('\0') != std::string::npos)
    throw Error(file + ": not a text file (it contains a NUL byte)");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    std::ostringstream s;
    s << file << ":" << e.mark.line + 1 << ":" << e.mark.column + 1
      << ": YAML syntax error: " << e.msg;
    throw Error(s.str());
  }
  if (!root || root.IsNull()) throw Error(file + ": the file is empty");
  YamlReader r(root, file);
  r.require_map();
  return r;
}

std::string YamlReader::location(const YAML::Node& n) const {
  std::ostringstream s;
  s << file_;
  if (n && n.Mark().line >= 0) s << ":" << n.Mark().line + 1 << ":" << n.Mark().column + 1;
  return s.str();
}

std::string YamlReader::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void YamlReader::fail(const std::string& key, const std::string& what) const {
  const YAML::Node& n = key.empty() ? node_ : node_[key];
  std::ostringstream s;
  s << location(n ? n : node_) << ": " << (key.empty() ? path_ : key_path(key));
  if (n && n.IsScalar()) s << " = '" << n.Scalar() << "'";
  s << ": " << what;
  throw Error(s.str());
}

void YamlReader::require_map() const {
  if (!node_.IsMap()) {
    std::ostringstream s;
    s << location(node_) << ": " << (path_.empty() ? "the document" : path_)
      << " must be a mapping of keys to values";
    throw Error(s.str());
  }
}

bool YamlReader::has(const std::string& key) const {
  const YAML::Node& n = node_;
  return n.IsMap() && n[key] && !n[key].IsNull();
}

void YamlReader::check_keys(const std::vector<std::string>& allowed) const {
  std::vector<std::pair<std::string, int>> seen;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (!it->first.IsScalar()) {
      std::ostringstream s;
      s << location(it->first) << ": " << (path_.empty() ? "the document" : path_)
        << ": keys must be plain names, not lists or mappings";
      throw Error(s.str());
    }
    const std::string key = it->first.Scalar();
    for (const auto& [k, line] : seen)
      if (k == key) {
        std::ostringstream s;
        s << location(it->first) << ": duplicate key '" << key_path(key) << "' (first at line "
          << line << ")";
        throw Error(s.str());
      }
    seen.emplace_back(key, it->first.Mark().line + 1);
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::ostringstream s;
    s << location(it->first) << ": unknown key '" << key_path(key) << "'";
    const std::string hint = closest_match(key, allowed);
    if (!hint.empty()) s << " (did you mean '" << hint << "'?)";
    s << "; expected one of:";
    for (const auto& a : allowed) s << " " << a;
    throw Error(s.str());
  }
}

YamlReader YamlReader::child(const std::string& key) const {
  const YAML::Node& n = node_;
  YamlReader c(n[key], file_, key_path(key));
  c.require_map();
  return c;
}

double YamlReader::to_number(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(key, "expected a number");
  const std::string text = n.Scalar();
  double v = 0.0;
  if (!parse_number(text, v)) {
    std::ostringstream s;
    s << location(n) << ": " << key_path(key) << " = '" << text << "': expected a number";
    throw Error(s.str());
  }
  if (!std::isfinite(v)) {
    std::ostringstream s;
    s << location(n) << ": " << key_path(key) << " = '" << text << "': must be finite";
    throw Error(s.str());
  }
  return v;
}

double YamlReader::number(const std::string& key) const {
  if (!has(key)) {
    std::ostringstream s;
    s << location(node_) << ": " << key_path(key) << ": missing value (a number is required)";
    throw Error(s.str());
  }
  const YAML::Node& n = node_;
  return to_number(n[key], key);
}

double YamlReader::number_or(const std::string& key, double fallback) const {
  return has(key) ? number(key) : fallback;
}

int YamlReader::integer_or(const std::string& key, int fallback) const {
  if (!has(key)) return fallback;
  const double v = number(key);
  if (v != std::floor(v) || std::abs(v) > 1e9) fail(key, "expected a whole number");
  return static_cast<int>(v);
}

bool YamlReader::boolean_or(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  const YAML::Node& n = node_;
  const std::string t = n[key].IsScalar() ? n[key].Scalar() : "";
  if (t == "true" || t == "yes" || t == "on") return true;
  if (t == "false" || t == "no" || t == "off") return false;
  fail(key, "expected true or false");
}

std::string YamlReader::string_or(const std::string& key, const std::string& fallback) const {
  if (!has(key)) return fallback;
  const YAML::Node& n = node_;
  if (!n[key].IsScalar()) fail(key, "expected a string");
  return n[key].Scalar();
}

std::string YamlReader::choice_or(const std::string& key, const std::string& fallback,
                                  const std::vector<std::string>& choices) const {
  const std::string v = string_or(key, fallback);
  if (std::find(choices.begin(), choices.end(), v) != choices.end()) return v;
  std::string what = "expected one of:";
  for (const auto& c : choices) what += " " + c;
  const std::string hint = closest_match(v, choices);
  if (!hint.empty()) what += " (did you mean '" + hint + "'?)";
  fail(key, what);
}

std::vector<double> YamlReader::numbers(const std::string& key, std::size_t size) const {
  const YAML::Node& n = node_;
  if (!has(key)) fail(key, "missing value (a list of numbers is required)");
  const YAML::Node list = n[key];
  if (!list.IsSequence()) fail(key, "expected a list of numbers, e.g. [1, 2, 3]");
  if (size > 0 && list.size() != size) {
    std::ostringstream s;
    s << location(list) << ": " << key_path(key) << ": expected " << size
      << " numbers, got " << list.size();
    throw Error(s.str());
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < list.size(); ++i)
    out.push_back(to_number(list[i], key + "[" + std::to_string(i) + "]"));
  return out;
}

Vector<double, 4> YamlReader::vec4_or(const std::string& key,
                                      const Vector<double, 4>& fallback) const {
  if (!has(key)) return fallback;
  const YAML::Node& n = node_;
  if (n[key].IsScalar()) return Vector<double, 4>::Constant(number(key));
  const std::vector<double> v = numbers(key, 4);
  return Vector<double, 4>(v[0], v[1], v[2], v[3]);
}

void YamlReader::require_min(const std::string& key, double value, double lo,
                             bool strict) const {
  if (strict ? value > lo : value >= lo) return;
  std::ostringstream s;
  s << "must be " << (strict ? "> " : ">= ") << lo;
  fail(key, s.str());
}

std::vector<YamlReader> YamlReader::sequence(const std::string& key) const {
  const YAML::Node& n = node_;
  if (!has(key) || !n[key].IsSequence()) fail(key, "expected a list");
  std::vector<YamlReader> out;
  const YAML::Node list = n[key];
  for (std::size_t i = 0; i < list.size(); ++i)
    out.emplace_back(list[i], file_, key_path(key) + "[" + std::to_string(i) + "]");
  return out;
}

}  // namespace robotune
