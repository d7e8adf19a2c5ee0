#pragma once
// The robot files the chain benchmarks read (the same URDF for robotune and its peers).

#include <string>

namespace robotune::bench {

struct RobotFile {
  const char* name;
  const char* file;
  const char* base;
  const char* tip;
};
inline constexpr RobotFile kUr5{"ur5", "robots/ur5.urdf", "base_link", "tool0"};
inline constexpr RobotFile kPanda{"panda", "robots/panda.urdf", "panda_link0", "panda_link8"};

inline std::string path_of(const RobotFile& r) { return std::string(ROBOTUNE_SOURCE_DIR) + "/" + r.file; }

}  // namespace robotune::bench
