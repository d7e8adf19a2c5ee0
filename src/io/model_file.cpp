#include "robotune/types.hpp"
#include "robotune/io/model_file.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "robotune/error.hpp"
#include "robotune/io/atomic_file.hpp"
#include "robotune/io/input_file.hpp"
#include "io/yaml_reader.hpp"

namespace robotune {

using Model = ScaraModel<double>;

ScaraModel<double> load_model_file(const std::string& path, const JointLimits<4>& limits) {
  std::string text;
  try {
    text = read_input_file(path, "model file");
  } catch (const Error& e) {
    throw Error(std::string(e.what()) + "; the controller model must be nominal, exact, or a "
                "model file written by 'robotune identify'");
  }
  return with_yaml_errors(path, [&] { return parse_model(text, path, limits); });
}

ScaraModel<double> parse_model(const std::string& text, const std::string& path,
                               const JointLimits<4>& limits) {
  const YamlReader root = YamlReader::parse(text, path);
  if (root.string_or("robot", "scara") == "serial_chain")
    root.fail("robot", "this is the model file of a robot given as a file; the problem's robot is the SCARA of "
                       "its parameters (give a model file that 'robotune identify' wrote for it)");
  root.check_keys({"robot", "kinematics", "g0", "base_parameters", "standard_deviations",
                   "source"});
  root.choice_or("robot", "scara", {"scara"});
  const YamlReader kin = root.child("kinematics");
  kin.check_keys({"d0", "a1", "a2"});
  const double d0 = kin.number("d0"), a1 = kin.number("a1"), a2 = kin.number("a2");
  kin.require_min("a1", a1, 0.0, true);
  kin.require_min("a2", a2, 0.0, true);
  const double g0 = root.number_or("g0", 9.81);
  root.require_min("g0", g0, 0.0, false);  // as robot.parameters.g0 in a problem file
  const YamlReader bp = root.child("base_parameters");
  std::vector<std::string> names(Model::kBaseParameterNames.begin(),
                                 Model::kBaseParameterNames.end());
  bp.check_keys(names);
  Model::BaseParameters pi;
  for (int i = 0; i < Model::kNumBaseParameters; ++i) pi(i) = bp.number(names[i]);
  // Viscous friction F_ii = kr_i² Fm_i: >= 0 as Fm_i in a problem file (a negative one
  // is an energy source).
  for (const char* f : {"F11", "F22", "F33", "F44"}) {
    const int i = static_cast<int>(std::find(names.begin(), names.end(), f) - names.begin());
    if (pi(i) < 0.0) bp.fail(f, "viscous friction must be >= 0 (a negative one feeds energy in)");
  }
  const Model model(d0, a1, a2, g0, pi, limits);
  // B̂ must be positive definite for the controller (and for the plant's forward dynamics).
  for (double q2 : {-kPi, -kPi / 2, 0.0, kPi / 2}) {
    const Matrix<double, 4> B = model.inertia_matrix(Vector<double, 4>(0, q2, 0, 0));
    if (B.llt().info() != Eigen::Success) {
      std::ostringstream s;
      s << "B is not positive definite at theta2 = " << q2 << " rad";
      bp.fail("", s.str());
    }
  }
  return model;
}

void write_model_file(const std::string& path, const ScaraModel<double>& model,
                      const Vector<double, 13>* std_dev, const std::string& comment) {
  write_file_atomically(path, [&](std::ostream& out) {
    out << "# robotune model file: a controller model in base parameters (see\n"
        << "# include/robotune/model/scara.hpp for their definitions).\n";
    if (!comment.empty()) out << "# " << comment << "\n";
    out << "robot: scara\n"
        << "kinematics: {d0: " << model.d0() << ", a1: " << model.a1() << ", a2: " << model.a2()
        << "}\n"
        << "g0: " << model.gravity() << "\n"
        << "base_parameters:\n";
    for (int i = 0; i < Model::kNumBaseParameters; ++i)
      out << "  " << Model::kBaseParameterNames[i] << ": " << model.parameters()(i) << "\n";
    if (std_dev) {
      out << "standard_deviations:\n";
      for (int i = 0; i < Model::kNumBaseParameters; ++i)
        out << "  " << Model::kBaseParameterNames[i] << ": " << (*std_dev)(i) << "\n";
    }
  });
}

}  // namespace robotune
