#pragma once
// Runs a shell command and captures its exit status, stdout and stderr (for CLI tests).

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace robotune::testing {

struct CommandResult {
  int status = -1;
  std::string out;
  std::string err;
};

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline CommandResult run_command(const std::string& command) {
  static int counter = 0;
  const std::string base = ::testing::TempDir() + "robotune_cmd_" +
                           std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const int rc =
      std::system((command + " > " + base + ".out 2> " + base + ".err < /dev/null").c_str());
  CommandResult r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + WTERMSIG(rc);
  r.out = read_text(base + ".out");
  r.err = read_text(base + ".err");
  std::remove((base + ".out").c_str());
  std::remove((base + ".err").c_str());
  return r;
}

//! The robotune CLI binary of this build.
inline std::string cli() { return ROBOTUNE_CLI_PATH; }

//! Writes `text` to a fresh temporary file and returns its path.
inline std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace robotune::testing
