// libFuzzer target: the gains-file loader, and the round trip of what it accepts through
// the writer's YAML emitter (a gains file the toolbox writes is one it can read).
#include <cstdint>
#include <cstdlib>
#include <string>

#include <yaml-cpp/yaml.h>

#include "robotune/error.hpp"
#include "robotune/tuning/gains_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  robotune::GainsFile f;
  try {
    f = robotune::parse_gains(text, "fuzz_gains.yaml");
  } catch (const robotune::Error&) {
    return 0;
  }
  // Whatever strings it holds (quotes, backslashes, line breaks), the emitted text must
  // parse back to the same fields.
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "problem" << YAML::Value << YAML::DoubleQuoted << f.problem
    << YAML::Key << "controller" << YAML::Value << YAML::DoubleQuoted << robotune::choice_name(f.controller)
    << YAML::Key << "gains" << YAML::Value << YAML::BeginMap << YAML::Key << "kp" << YAML::Value
    << f.gains.kp(0) << YAML::EndMap << YAML::EndMap;
  const robotune::GainsFile back = robotune::parse_gains(e.c_str(), "fuzz_gains_back.yaml");
  if (back.problem != f.problem || back.controller != f.controller) std::abort();
  return 0;
}
