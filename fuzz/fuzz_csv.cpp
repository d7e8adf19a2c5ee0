// libFuzzer target: the identification CSV loader. Any input must load or be a
// robotune::Error naming the row and column.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

#include "robotune/error.hpp"
#include "robotune/identification/data_log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = "/tmp/robotune_fuzz_" + std::to_string(::getpid()) + ".csv";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    robotune::IdentificationData d = robotune::load_data_csv(path, 1);
    if (d.size() >= 5 && !d.has_derivatives) robotune::estimate_derivatives(d, 20.0);
  } catch (const robotune::Error&) {
  }
  return 0;
}
