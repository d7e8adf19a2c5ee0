// libFuzzer target: the model-file loaders, the SCARA's (base parameters, kinematics, the
// B ≻ 0 and friction checks) and a robot file's (joints and standard parameters, here of a
// two-joint chain). Any input must end in a model or a robotune::Error, never in a crash.
#include <cstdint>
#include <string>
#include <vector>

#include "robotune/error.hpp"
#include "robotune/io/chain_model_file.hpp"
#include "robotune/io/model_file.hpp"
#include "robotune/model/joint_limits.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const robotune::ScaraModel<double> m =
        robotune::parse_model(text, "fuzz_model.yaml", robotune::JointLimits<4>{});
    const robotune::Vector<double, 4> q = robotune::Vector<double, 4>::Zero();
    (void)m.inertia_matrix(q);
  } catch (const robotune::Error&) {
  }
  static const std::vector<std::string> joints{"joint1", "joint2"};
  static const std::vector<std::string> names{
      "m1",  "mx1", "my1", "mz1", "Ixx1", "Ixy1", "Ixz1", "Iyy1", "Iyz1", "Izz1", "m2",   "mx2",  "my2",  "mz2",
      "Ixx2", "Ixy2", "Ixz2", "Iyy2", "Iyz2", "Izz2", "Im1", "Im2", "Fv1", "Fv2", "Fc+1", "Fc+2", "Fc-1", "Fc-2"};
  static const robotune::ChainModelFile expected = [] {
    robotune::ChainModelFile m;
    m.joints = joints;
    m.parameter_names = names;
    m.kinematics.resize(2);
    for (auto& k : m.kinematics) k.type = "revolute";
    m.kinematics[1].xyz = Eigen::Vector3d(0.5, 0, 0);
    return m;
  }();
  try {
    (void)robotune::parse_chain_model(text, "fuzz_chain_model.yaml", expected);
  } catch (const robotune::Error&) {
  }
  return 0;
}
