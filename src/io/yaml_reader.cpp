#include "io/yaml_reader.hpp"

#include <yaml-cpp/depthguard.h>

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

namespace {

// The deepest flow nesting of `text` outside quotes and comments, with the line where the
// limit is first passed (0 when it is not).
int flow_nesting_overflow(const std::string& text, int limit) {
  int depth = 0, line = 1;
  char quote = 0;
  bool comment = false;
  char prev = '\n';
  for (char c : text) {
    if (c == '\n') {
      ++line;
      comment = false;
      if (quote == 0) prev = c;
      continue;
    }
    if (comment) continue;
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '#' && (prev == ' ' || prev == '\t' || prev == '\n')) {
      comment = true;
    } else if (c == '"' || c == '\'') {
      if (prev == ' ' || prev == '\t' || prev == '\n' || prev == '[' || prev == '{' ||
          prev == ',' || prev == ':')
        quote = c;
    } else if (c == '[' || c == '{') {
      if (++depth > limit) return line;
    } else if (c == ']' || c == '}') {
      if (depth > 0) --depth;
    }
    prev = c;
  }
  return 0;
}

void check_duplicate_keys(const YAML::Node& n, const std::string& file, const std::string& path,
                          int depth) {
  if (depth > 4 * kMaxYamlNesting) return;  // yaml-cpp's own depth guard stops far sooner
  if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i)
      check_duplicate_keys(n[i], file, path + "[" + std::to_string(i) + "]", depth + 1);
    return;
  }
  if (!n.IsMap()) return;
  std::vector<std::pair<std::string, int>> seen;
  for (auto it = n.begin(); it != n.end(); ++it) {
    if (!it->first.IsScalar()) continue;  // reported by check_keys where keys are read
    const std::string key = it->first.Scalar();
    const std::string full = path.empty() ? key : path + "." + key;
    for (const auto& [k, line] : seen)
      if (k == key) {
        std::ostringstream s;
        s << file << ":" << it->first.Mark().line + 1 << ":" << it->first.Mark().column + 1
          << ": duplicate key '" << full << "' (first at line " << line << ")";
        throw Error(s.str());
      }
    seen.emplace_back(key, it->first.Mark().line + 1);
    check_duplicate_keys(it->second, file, full, depth + 1);
  }
}

// Whether `n` is `root` or one of its descendants (node identity).
bool contains(const YAML::Node& root, const YAML::Node& n, int depth) {
  if (root.is(n)) return true;
  if (depth > 4 * kMaxYamlNesting) return false;
  if (root.IsMap()) {
    for (auto it = root.begin(); it != root.end(); ++it)
      if (contains(it->first, n, depth + 1) || contains(it->second, n, depth + 1)) return true;
  } else if (root.IsSequence()) {
    for (auto it = root.begin(); it != root.end(); ++it)
      if (contains(*it, n, depth + 1)) return true;
  }
  return false;
}

// True when every non-blank line is a comment (or a directive / document marker).
bool only_comments(const std::string& text) {
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l)) {
    const auto first = l.find_first_not_of(" \t\r");
    if (first == std::string::npos || l[first] == '#' || l[first] == '%') continue;
    if (l.compare(first, 3, "---") == 0 || l.compare(first, 3, "...") == 0) continue;
    return false;
  }
  return true;
}

}  // namespace

YAML::Node parse_yaml_document(const std::string& text, const std::string& file) {
  if (text.find('\0') != std::string::npos)
    throw Error(file + ": not a text file (it contains a NUL byte)");
  if (const int line = flow_nesting_overflow(text, kMaxYamlNesting))
    throw Error(file + ":" + std::to_string(line) + ": nesting deeper than " +
                std::to_string(kMaxYamlNesting) + " levels of [ ] or { } (the limit)");
  // A second document: a `---` line after content. (Detected by scanning, not with
  // YAML::LoadAll, which loops forever on some malformed input in yaml-cpp 0.7.)
  {
    bool content = false;
    int line = 0;
    std::size_t pos = 0;
    while (pos <= text.size()) {
      const std::size_t end = std::min(text.find('\n', pos), text.size());
      const std::string l = text.substr(pos, end - pos);
      ++line;
      const bool marker = l.compare(0, 3, "---") == 0 &&
                          (l.size() == 3 || l[3] == ' ' || l[3] == '\t' || l[3] == '\r');
      if (marker && content) {
        throw Error(file + ":" + std::to_string(line) +
                    ": a second YAML document (after '---'); the file must hold exactly one");
      }
      const auto first = l.find_first_not_of(" \t\r");
      if (!marker && first != std::string::npos && l[first] != '#' && l[first] != '%') content = true;
      pos = end + 1;
    }
  }
  std::vector<YAML::Node> docs;
  try {
    docs.push_back(YAML::Load(text));
  } catch (const YAML::DeepRecursion& e) {
    std::ostringstream s;
    s << file << ":" << e.mark.line + 1 << ":" << e.mark.column + 1
      << ": YAML nesting deeper than the parser's limit of 2000 levels";
    throw Error(s.str());
  } catch (const YAML::Exception& e) {
    std::ostringstream s;
    s << file << ":" << e.mark.line + 1 << ":" << e.mark.column + 1
      << ": YAML syntax error: " << e.msg;
    throw Error(s.str());
  }
  if (docs.size() > 1) {
    std::ostringstream s;
    s << file;
    if (docs[1].Mark().line >= 0) s << ":" << docs[1].Mark().line + 1;
    s << ": a second YAML document (after '---'); the file must hold exactly one";
    throw Error(s.str());
  }
  if (docs.empty() || !docs[0] || docs[0].IsNull()) {
    // yaml-cpp 0.7 reads some malformed text (a document opening with a flow indicator such
    // as ',') as no document at all: say so rather than calling a non-empty file empty.
    if (text.find_first_not_of(" \t\r\n") == std::string::npos || only_comments(text))
      throw Error(file + ": the file is empty");
    throw Error(file + ":1: the YAML parser read no value from this text (malformed YAML: "
                "check the first line)");
  }
  check_duplicate_keys(docs[0], file, "", 0);
  return docs[0];
}

YamlReader::YamlReader(YAML::Node node, std::string file, std::string path,
                       std::shared_ptr<const YamlOrigins> origins)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)),
      origins_(std::move(origins)) {}

YamlReader YamlReader::parse(const std::string& text, const std::string& file) {
  YamlReader r(parse_yaml_document(text, file), file);
  r.require_map();
  return r;
}

std::string YamlReader::location(const YAML::Node& node) const {
  YAML::Node n = node;
  std::string file = file_;
  if (origins_ && n.IsDefined()) {
    for (const auto& [built, over] : origins_->merged)
      if (n.is(built)) {
        n = over;
        break;
      }
    for (const auto& [name, root] : origins_->files)
      if (contains(root, n, 0)) {
        file = name;
        break;
      }
  }
  std::ostringstream s;
  s << file;
  if (n.IsDefined() && n.Mark().line >= 0)
    s << ":" << n.Mark().line + 1 << ":" << n.Mark().column + 1;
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
  if (!has(key)) {
    std::ostringstream s;
    s << location(node_) << ": " << key_path(key) << ": missing section";
    throw Error(s.str());
  }
  YamlReader c(n[key], file_, key_path(key), origins_);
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
  if (v != std::floor(v)) fail(key, "expected a whole number");
  if (std::abs(v) > 1e9) fail(key, "out of range: whole numbers from -1e9 to 1e9 are allowed");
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

namespace {

// Well-formed UTF-8 (RFC 3629): YAML text is Unicode, and yaml-cpp's emitter does not
// write other bytes back as they were, so a string that is not UTF-8 would not survive a
// file the toolbox writes and reads again.
bool is_utf8(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t extra = 0;
    if (c < 0x80) extra = 0;
    else if (c >= 0xC2 && c <= 0xDF) extra = 1;
    else if (c >= 0xE0 && c <= 0xEF) extra = 2;
    else if (c >= 0xF0 && c <= 0xF4) extra = 3;
    else return false;  // a continuation byte first, an overlong lead, or beyond U+10FFFF
    if (s.size() - i <= extra && extra > 0) return false;  // truncated sequence
    for (std::size_t k = 1; k <= extra; ++k)
      if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return false;
    if (extra >= 2) {
      const auto d = static_cast<unsigned char>(s[i + 1]);
      if ((c == 0xE0 && d < 0xA0) || (c == 0xED && d >= 0xA0) ||  // overlong, surrogates
          (c == 0xF0 && d < 0x90) || (c == 0xF4 && d >= 0x90))    // overlong, > U+10FFFF
        return false;
    }
    i += extra + 1;
  }
  return true;
}

}  // namespace

std::string YamlReader::string_or(const std::string& key, const std::string& fallback) const {
  if (!has(key)) return fallback;
  const YAML::Node& n = node_;
  if (!n[key].IsScalar()) fail(key, "expected a string");
  const std::string v = n[key].Scalar();
  if (!is_utf8(v)) fail(key, "not valid UTF-8 text (YAML strings are Unicode)");
  return v;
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

Eigen::VectorXd YamlReader::vector_or(const std::string& key, int n, double fallback,
                                      const std::string& what) const {
  if (!has(key)) return Eigen::VectorXd::Constant(n, fallback);
  const YAML::Node& node = node_;
  if (node[key].IsScalar()) return Eigen::VectorXd::Constant(n, number(key));
  if (node[key].IsSequence() && static_cast<int>(node[key].size()) != n) {
    std::ostringstream s;
    s << location(node[key]) << ": " << key_path(key) << ": " << node[key].size() << " values given; "
      << what << " has " << n << " (one value per joint, or one number for all)";
    throw Error(s.str());
  }
  const std::vector<double> v = numbers(key, static_cast<std::size_t>(n));
  return Eigen::Map<const Eigen::VectorXd>(v.data(), n);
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
    out.emplace_back(list[i], file_, key_path(key) + "[" + std::to_string(i) + "]", origins_);
  return out;
}

}  // namespace robotune
