// Model files of a robot given as a file (io/chain_model_file.hpp).

#include "robotune/io/chain_model_file.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "robotune/error.hpp"
#include "robotune/io/atomic_file.hpp"
#include "robotune/io/input_file.hpp"
#include "io/yaml_reader.hpp"

namespace robotune {
namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// A YAML double-quoted scalar (base-parameter names hold '+' and spaces).
std::string quoted(const std::string& text) {
  std::string s = "\"";
  for (char c : text) s += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return s + "\"";
}

const char* type_name(JointType t) {
  return t == JointType::kPrismatic ? "prismatic" : t == JointType::kContinuous ? "continuous" : "revolute";
}

std::string list(const Eigen::VectorXd& v) {
  std::ostringstream s;
  s << std::setprecision(std::numeric_limits<double>::max_digits10) << "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v(i);
  return s.str() + "]";
}

// v in messages: enough digits to be given back and pass the width's check.
std::string number_text(double v) {
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

// The file's Coulomb widths (the default on every joint when it has none) into m, checked
// against the expected ones on each joint whose F_c+ or F_c- is not 0: under another
// width the same coefficients are another friction.
void check_coulomb_widths(const YamlReader& root, ChainModelFile& m, const ChainModelFile& expected) {
  const std::size_t n = m.joints.size();
  const bool given = root.has("coulomb_width");
  const std::vector<double> w = given ? root.numbers("coulomb_width", n) : std::vector<double>(n, kCoulombWidth);
  for (std::size_t j = 0; j < n; ++j)
    if (!(w[j] > 0.0) || !std::isfinite(w[j]))
      root.fail("coulomb_width", "joint '" + m.joints[j] + "': " + number_text(w[j]) + " (limit: > 0)");
  const auto index = [&](const std::string& name) {
    const auto it = std::find(m.parameter_names.begin(), m.parameter_names.end(), name);
    return it == m.parameter_names.end() ? -1 : static_cast<Eigen::Index>(it - m.parameter_names.begin());
  };
  std::string which, give;
  int differ = 0;
  for (std::size_t j = 0; j < n; ++j) {
    m.kinematics[j].coulomb_width = w[j];
    const double want = expected.kinematics.at(j).coulomb_width;
    if (std::abs(w[j] - want) <= 1e-9 * want) continue;
    const std::string k = std::to_string(j + 1);
    const Eigen::Index pos = index("Fc+" + k), neg = index("Fc-" + k);
    const bool coulomb = (pos >= 0 && m.parameters(pos) != 0.0) || (neg >= 0 && m.parameters(neg) != 0.0);
    if (!coulomb) continue;
    const std::string unit = m.kinematics[j].type == "prismatic" ? " m/s" : " rad/s";
    which += std::string(differ ? ", " : "") + "'" + m.joints[j] + "' " + number_text(w[j]) + unit + " (the problem's " +
             number_text(want) + ")";
    give += std::string(differ ? ", " : "") + "robot.drives." + m.joints[j] + ".coulomb_width: " + number_text(w[j]);
    ++differ;
  }
  if (differ == 0) return;
  const std::string what =
      "the file's F_c+ and F_c- were identified with other Coulomb widths than the problem's robot has, on joint" +
      std::string(differ > 1 ? "s " : " ") + which +
      ": the same coefficients under another width tanh(qd/w) are another friction. Load it into a problem whose robot "
      "has the file's widths (" +
      give + "; the drives are the simulated plant's too), or identify the model on this problem";
  if (given) root.fail("coulomb_width", what);
  // No line to name: the key is not in the file (written before it was), which means the default width.
  throw Error(root.file() + ": coulomb_width (not in the file: the default " + number_text(kCoulombWidth) + "): " + what);
}

}  // namespace

ChainModelFile chain_model_of(const ChainDescription& chain, const std::vector<std::string>& parameter_names) {
  ChainModelFile m;
  m.parameter_names = parameter_names;
  for (const JointDescription& j : chain.joints) {
    m.joints.push_back(j.name);
    ChainModelFile::Joint k;
    k.type = type_name(j.type);
    k.axis = j.axis.normalized();
    k.xyz = j.origin_xyz;
    const Eigen::Quaterniond u = j.origin_rotation.normalized();
    k.quaternion << u.w(), u.x(), u.y(), u.z();
    k.coulomb_width = j.friction.coulomb_width;
    m.kinematics.push_back(k);
  }
  return m;
}

ChainModelFile load_chain_model_file(const std::string& path, const ChainModelFile& expected) {
  std::string text;
  try {
    text = read_input_file(path, "model file");
  } catch (const Error& e) {
    throw Error(std::string(e.what()) + "; the controller model must be nominal, exact, or a "
                "model file written by 'robotune identify' on this robot");
  }
  return parse_chain_model(text, path, expected);
}

ChainModelFile parse_chain_model(const std::string& text, const std::string& path, const ChainModelFile& expected) {
  const std::vector<std::string>& joints = expected.joints;
  const std::vector<std::string>& parameter_names = expected.parameter_names;
  return with_yaml_errors(path, [&] {
    const YamlReader root = YamlReader::parse(text, path);
    const std::string robot = root.string_or("robot", "");
    if (robot == "scara")
      root.fail("robot", "this is a SCARA model file; the problem's robot is a chain file (give a model file that "
                         "'robotune identify' wrote for it)");
    if (robot != "serial_chain") root.fail("robot", "expected 'serial_chain' (a model file of a robot given as a file)");
    root.check_keys(
        {"robot", "robot_file", "joints", "kinematics", "coulomb_width", "parameters", "base_parameters", "source"});
    ChainModelFile m;
    m.path = path;
    m.robot_file = root.string_or("robot_file", "");
    if (!root.has("joints") || !root.node()["joints"].IsSequence()) root.fail("joints", "expected the list of joint names");
    for (const YAML::Node& j : root.node()["joints"]) {
      if (!j.IsScalar()) root.fail("joints", "expected joint names");
      m.joints.push_back(j.as<std::string>());
    }
    if (m.joints != joints)
      root.fail("joints", "the model file's joints [" + joined(m.joints) + "] are not the problem's robot's [" +
                              joined(joints) + "]: it was written for another robot");
    // The kinematics, joint by joint: the parameters are a model of these only.
    const std::vector<YamlReader> kin = root.sequence("kinematics");
    if (kin.size() != joints.size())
      root.fail("kinematics", std::to_string(kin.size()) + " joints given; the problem's robot has " +
                                  std::to_string(joints.size()));
    for (std::size_t j = 0; j < kin.size(); ++j) {
      const YamlReader& k = kin[j];
      k.check_keys({"type", "axis", "xyz", "quaternion"});
      const ChainModelFile::Joint& want = expected.kinematics.at(j);
      ChainModelFile::Joint got;
      got.type = k.choice_or("type", "", {"revolute", "continuous", "prismatic"});
      const std::vector<double> axis = k.numbers("axis", 3), xyz = k.numbers("xyz", 3), quat = k.numbers("quaternion", 4);
      got.axis = Eigen::Vector3d(axis[0], axis[1], axis[2]);
      got.xyz = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
      got.quaternion = Eigen::Vector4d(quat[0], quat[1], quat[2], quat[3]);
      const std::string other = ": the problem's robot has " ;
      const std::string tail = ": the model file was written for another robot (robot_file " + m.robot_file + ")";
      if (got.type != want.type) k.fail("type", got.type + other + want.type + tail);
      if (!((got.axis - want.axis).norm() <= 1e-9)) k.fail("axis", list(got.axis) + other + list(want.axis) + tail);
      if (j > 0) {  // joint 1's origin carries the mount
        if (!((got.xyz - want.xyz).norm() <= 1e-9)) k.fail("xyz", list(got.xyz) + other + list(want.xyz) + tail);
        const double n = got.quaternion.norm();
        if (!(std::abs(std::abs(got.quaternion.dot(want.quaternion)) / n - 1.0) <= 1e-12))
          k.fail("quaternion", list(got.quaternion) + other + list(want.quaternion) + tail);
      }
      m.kinematics.push_back(got);
    }
    const YamlReader p = root.child("parameters");
    p.check_keys(parameter_names);
    m.parameter_names = parameter_names;
    m.parameters.resize(static_cast<Eigen::Index>(parameter_names.size()));
    for (std::size_t i = 0; i < parameter_names.size(); ++i) {
      const double v = p.number(parameter_names[i]);  // a missing key is an error naming it
      if (!std::isfinite(v)) p.fail(parameter_names[i], "must be a finite number");
      m.parameters(static_cast<Eigen::Index>(i)) = v;
    }
    check_coulomb_widths(root, m, expected);
    return m;
  });
}

void write_chain_model_file(const std::string& path, const ChainModelFile& m, const std::string& comment) {
  if (static_cast<std::size_t>(m.parameters.size()) != m.parameter_names.size())
    throw Error("write_chain_model_file: " + std::to_string(m.parameters.size()) + " parameters and " +
                std::to_string(m.parameter_names.size()) + " names");
  write_file_atomically(path, [&](std::ostream& out) {
    out << std::setprecision(std::numeric_limits<double>::max_digits10);
    out << "# robotune model file: the controller model of a robot given as a file, in standard\n"
        << "# parameters pi (the order of SerialChain::parameters; include/robotune/io/chain_model_file.hpp).\n";
    if (!comment.empty()) out << "# " << comment << "\n";
    out << "robot: serial_chain\n"
        << "robot_file: " << quoted(m.robot_file) << "\n"
        << "joints: [";
    for (std::size_t j = 0; j < m.joints.size(); ++j) out << (j ? ", " : "") << quoted(m.joints[j]);
    out << "]\n"
        << "kinematics:  # per joint: type, axis, origin xyz and rotation (w, x, y, z) in the previous frame\n";
    for (const ChainModelFile::Joint& k : m.kinematics)
      out << "  - {type: " << k.type << ", axis: " << list(k.axis) << ", xyz: " << list(k.xyz)
          << ", quaternion: " << list(k.quaternion) << "}\n";
    out << "coulomb_width: [";  // per joint, as the kinematics
    for (std::size_t j = 0; j < m.kinematics.size(); ++j) out << (j ? ", " : "") << m.kinematics[j].coulomb_width;
    out << "]  # per joint: w of the Coulomb sign tanh(qd/w) F_c+ and F_c- are for [rad/s or m/s]\n";
    out << "parameters:\n";
    for (std::size_t i = 0; i < m.parameter_names.size(); ++i)
      out << "  " << quoted(m.parameter_names[i]) << ": " << m.parameters(static_cast<Eigen::Index>(i)) << "\n";
    if (!m.base_parameters.empty()) {
      out << "# The base parameters as identified (beta = F pi; a record, not read back).\n"
          << "base_parameters:\n";
      for (const ChainModelFile::Base& b : m.base_parameters)
        out << "  - {name: " << quoted(b.name) << ", estimate: " << b.estimate << ", std_dev: " << b.std_dev << "}\n";
    }
  });
}

}  // namespace robotune
