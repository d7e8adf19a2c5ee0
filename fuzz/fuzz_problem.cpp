// libFuzzer target: the problem-file loader (YAML parsing, validation, paths through IK).
// Any input must end in a Problem or a robotune::Error, never in a crash or a hang.
#include <cstdint>
#include <string>

#include "robotune/error.hpp"
#include "robotune/problem/load_problem.hpp"
#include "robotune/trajectory/problem_path.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const robotune::Problem p = robotune::parse_problem(text, "fuzz.yaml");
    if (p.trajectory.space == robotune::PathSpace::kOperational)
      robotune::operational_path(p, robotune::nominal_model(p));
  } catch (const robotune::Error&) {
  }
  return 0;
}
