#include "robotune/tuning/gains_file.hpp"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "robotune/error.hpp"
#include "robotune/io/atomic_file.hpp"
#include "robotune/io/input_file.hpp"
#include "io/yaml_reader.hpp"

namespace robotune {

namespace {

bool is_hex16(const std::string& s) {
  if (s.size() != 16) return false;
  for (char c : s)
    if (!std::isxdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

}  // namespace

std::string problem_reference(const std::string& problem_path, const std::string& gains_path) {
  namespace fs = std::filesystem;
  if (problem_path.empty() || problem_path[0] == '<') return problem_path;
  std::error_code ec;
  const fs::path problem = fs::absolute(problem_path, ec).lexically_normal();
  if (ec) return problem_path;
  const fs::path folder = fs::absolute(fs::path(gains_path).parent_path(), ec).lexically_normal();
  if (ec) return problem.string();
  const fs::path rel = problem.lexically_relative(folder);
  return rel.empty() ? problem.string() : rel.string();
}

GainsFile load_gains_file(const std::string& path) {
  const std::string text = read_input_file(path, "gains file");
  GainsFile f = with_yaml_errors(path, [&] { return parse_gains(text, path); });
  if (!f.problem.empty() && f.problem[0] != '<' && !std::filesystem::path(f.problem).is_absolute())
    f.problem = (std::filesystem::path(path).parent_path() / f.problem).lexically_normal().string();
  return f;
}

GainsFile parse_gains(const std::string& text, const std::string& path) {
  const YamlReader root = YamlReader::parse(text, path);
  root.check_keys({"problem", "problem_hash", "controller", "optimizer", "baseline_cost",
                   "tuned_cost", "gains"});
  GainsFile f;
  if (!root.has("problem"))
    root.fail("problem", "missing value (the problem the gains were tuned on: <seed> or a path)");
  f.problem = root.string_or("problem", f.problem);
  f.problem_hash = root.string_or("problem_hash", "");
  if (!f.problem_hash.empty() && !is_hex16(f.problem_hash))
    root.fail("problem_hash", "expected 16 hexadecimal digits (as robotune tune writes it)");
  f.controller = root.choice_or("controller", f.controller);
  f.optimizer = root.string_or("optimizer", "");
  f.baseline_cost = root.number_or("baseline_cost", 0.0);
  f.tuned_cost = root.number_or("tuned_cost", 0.0);
  if (!root.has("gains")) root.fail("gains", "missing section (the tuned gains)");
  const YamlReader g = root.child("gains");
  g.check_keys({"kp", "kd", "rho", "eps", "p_scale"});
  f.gains.kp = g.vec4_or("kp", f.gains.kp);
  f.gains.kd = g.vec4_or("kd", f.gains.kd);
  if ((f.gains.kp.array() <= 0).any()) g.fail("kp", "gains must be > 0");
  if ((f.gains.kd.array() <= 0).any()) g.fail("kd", "gains must be > 0");
  f.gains.rho = g.number_or("rho", f.gains.rho);
  g.require_min("rho", f.gains.rho, 0.0, false);
  f.gains.eps = g.number_or("eps", f.gains.eps);
  g.require_min("eps", f.gains.eps, 0.0, true);
  f.gains.p_scale = g.number_or("p_scale", f.gains.p_scale);
  g.require_min("p_scale", f.gains.p_scale, 0.0, true);
  return f;
}

void write_gains_file(const std::string& path, const GainsFile& f) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  auto vec = [&](const char* key, const Vector<double, 4>& v) {
    e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int i = 0; i < 4; ++i) e << v(i);
    e << YAML::EndSeq;
  };
  e << YAML::Comment("robotune gains file: evaluate with robotune simulate --gains <this file>");
  e << YAML::BeginMap;
  e << YAML::Key << "problem" << YAML::Value << YAML::DoubleQuoted << f.problem;
  if (!f.problem_hash.empty())
    e << YAML::Key << "problem_hash" << YAML::Value << YAML::DoubleQuoted << f.problem_hash;
  e << YAML::Key << "controller" << YAML::Value << YAML::DoubleQuoted << choice_name(f.controller);
  if (!f.optimizer.empty())
    e << YAML::Key << "optimizer" << YAML::Value << YAML::DoubleQuoted << f.optimizer;
  e << YAML::Key << "baseline_cost" << YAML::Value << f.baseline_cost;
  e << YAML::Key << "tuned_cost" << YAML::Value << f.tuned_cost;
  e << YAML::Key << "gains" << YAML::Value << YAML::BeginMap;
  vec("kp", f.gains.kp);
  e << YAML::Comment("[1/s^2]");
  vec("kd", f.gains.kd);
  e << YAML::Comment("[1/s]");
  e << YAML::Key << "rho" << YAML::Value << f.gains.rho;
  e << YAML::Key << "eps" << YAML::Value << f.gains.eps;
  e << YAML::Key << "p_scale" << YAML::Value << f.gains.p_scale;
  e << YAML::EndMap << YAML::EndMap;
  if (!e.good()) throw Error(path + ": cannot write the gains file: " + e.GetLastError());
  const std::string text = std::string(e.c_str()) + "\n";
  parse_gains(text, path);  // what we write, we can read
  write_file_atomically(path, [&](std::ostream& out) { out << text; });
}

}  // namespace robotune
