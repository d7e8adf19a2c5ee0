// libFuzzer target: the model-file loader (base parameters, kinematics, the B ≻ 0 and
// friction checks). Any input must end in a model or a robotune::Error, never in a crash.
#include <cstdint>
#include <string>

#include "robotune/error.hpp"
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
  return 0;
}
