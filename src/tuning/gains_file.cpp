#include "robotune/tuning/gains_file.hpp"

#include <fstream>
#include <sstream>

#include "robotune/error.hpp"
#include "robotune/io/atomic_file.hpp"
#include "robotune/io/input_file.hpp"
#include "io/yaml_reader.hpp"

namespace robotune {

GainsFile load_gains_file(const std::string& path) {
  const std::string text = read_input_file(path, "gains file");
  return with_yaml_errors(path, [&] { return parse_gains(text, path); });
}

GainsFile parse_gains(const std::string& text, const std::string& path) {
  const YamlReader root = YamlReader::parse(text, path);
  root.check_keys({"problem", "controller", "optimizer", "baseline_cost", "tuned_cost", "gains"});
  GainsFile f;
  f.problem = root.string_or("problem", f.problem);
  f.controller = root.choice_or("controller", f.controller, {"pd-gravity", "inverse-dynamics", "robust"});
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
  write_file_atomically(path, [&](std::ostream& out) {
    auto vec = [&](const Vector<double, 4>& v) {
      out << "[" << v(0) << ", " << v(1) << ", " << v(2) << ", " << v(3) << "]";
    };
    out << "# robotune gains file: evaluate with robotune simulate --gains " << path << "\n"
        << "problem: \"" << f.problem << "\"\n"
        << "controller: " << f.controller << "\n";
    if (!f.optimizer.empty()) out << "optimizer: " << f.optimizer << "\n";
    out << "baseline_cost: " << f.baseline_cost << "\n"
        << "tuned_cost: " << f.tuned_cost << "\n"
        << "gains:\n  kp: ";
    vec(f.gains.kp);
    out << "   # [1/s^2]\n  kd: ";
    vec(f.gains.kd);
    out << "   # [1/s]\n  rho: " << f.gains.rho << "\n  eps: " << f.gains.eps
        << "\n  p_scale: " << f.gains.p_scale << "\n";
  });
}

}  // namespace robotune
