// libFuzzer target: the robot loaders. Input starting with '<' goes to the URDF loader
// (urdfdom, chain selection, fixed-joint merging, plausibility checks), anything else to
// the DH-table loader; a loaded chain is then built and evaluated once. Any input must end
// in a chain or a robotune::Error, never in a crash.
#include <cstdint>
#include <string>

#include "robotune/error.hpp"
#include "robotune/model/serial_chain.hpp"
#include "robotune/robot/dh_loader.hpp"
#include "robotune/robot/urdf_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const robotune::ChainDescription d = !text.empty() && text[0] == '<'
                                             ? robotune::parse_urdf(text, "fuzz.urdf")
                                             : robotune::parse_dh(text, "fuzz_dh.yaml");
    const robotune::SerialChain<double, Eigen::Dynamic> chain(d);
    const Eigen::VectorXd q = Eigen::VectorXd::Zero(chain.dof());
    (void)chain.inverse_dynamics(q, q, q);
  } catch (const robotune::Error&) {
  }
  return 0;
}
