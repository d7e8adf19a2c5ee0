// One test per class of bad input, through the CLI: exit status 2, a message of at most
// three lines that names what is wrong, no crash, and nothing left in the output folder.
// tests/bad_inputs/ holds inputs found by fuzzing (regressions).

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "robotune/problem/load_problem.hpp"
#include "support/run_command.hpp"
#include "support/text_edit.hpp"

namespace robotune {
namespace {

using testing::cli;
using testing::run_command;
using testing::write_temp;

struct BadInput {
  std::string name;      // test label
  std::string command;   // after "robotune", with {out} for the output folder
  std::string expect;    // a fragment the message must contain
};

std::string seed() { return std::string(seed_problem_text()); }

std::string seed_with(const std::string& from, const std::string& to) {
  return testing::replace_once(seed(), from, to);
}

void check(const BadInput& c) {
  const std::string out = ::testing::TempDir() + "robotune_bad_" + c.name;
  std::filesystem::remove_all(out);
  std::string cmd = c.command;
  const std::size_t at = cmd.find("{out}");
  if (at != std::string::npos) cmd.replace(at, 5, out);
  const auto r = run_command(cli() + " " + cmd);
  EXPECT_EQ(r.status, 2) << c.name << ": " << r.err;
  EXPECT_FALSE(r.err.empty()) << c.name;
  const auto lines = std::count(r.err.begin(), r.err.end(), '\n');
  // One clear message (at most 3 lines with its hint), not a cascade of errors.
  EXPECT_LE(lines, 3) << c.name << ": " << r.err;
  EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.name << ": " << r.err;
  EXPECT_TRUE(!std::filesystem::exists(out) || std::filesystem::is_empty(out))
      << c.name << ": files left in " << out;
}

TEST(BadInputs, ProblemFiles) {
  const std::string empty = write_temp("empty.yaml", "");
  const std::string comments = write_temp("comments.yaml", "# nothing but a comment\n\n  # and another\n");
  const std::string syntax = write_temp("syntax.yaml", "robot: [1, 2\n  type: scara\n");
  const std::string junk = write_temp("junk.yaml", std::string("\x7f" "ELF\x02\x01\x01\0\0\0", 10) + "\xff\xfe");
  const std::string nan = write_temp("nan.yaml", seed_with("ml1: 25.0", "ml1: .nan"));
  const std::string inf = write_temp("inf.yaml", seed_with("Il1: 5.0", "Il1: .inf"));
  const std::string length = write_temp("len.yaml", seed_with("effort_limits: [100, 60, 700, 10]", "effort_limits: [100, 60]"));
  const std::string range = write_temp("range.yaml", seed_with("kr3: 50.0", "kr3: -50.0"));
  const std::string step = write_temp("step.yaml", seed_with("  step: 0.001                # [s]\n  duration", "  step: 0\n  duration"));
  const std::string neg = write_temp("negstep.yaml", seed_with("sample_step: 0.001", "sample_step: -0.001"));
  const std::string ctrl = write_temp("ctrl.yaml", seed_with("type: robust ", "type: robustt "));
  const std::string dup = write_temp("dup.yaml", seed_with("ml1: 25.0", "ml1: 25.0\n    ml1: 30.0"));
  for (const BadInput& c : std::vector<BadInput>{
           {"empty", "simulate --problem " + empty + " --out {out}", "empty"},
           {"comments", "simulate --problem " + comments + " --out {out}", "comments.yaml: the file is empty"},
           // Text that yaml-cpp 0.7 reads as no document: not "empty" (found by the fuzzer).
           {"no_value", "plan --problem " ROBOTUNE_SOURCE_DIR "/tests/bad_inputs/fuzz_loadall_hang.yaml --out {out}",
            "fuzz_loadall_hang.yaml:1: the YAML parser read no value"},
           {"syntax", "simulate --problem " + syntax + " --out {out}", "syntax.yaml:"},
           {"junk", "plan --problem " + junk + " --out {out}", "junk.yaml"},
           {"missing", "plan --problem /nonexistent/p.yaml --out {out}", "cannot open"},
           {"nan", "simulate --problem " + nan + " --out {out}", "ml1"},
           {"inf", "simulate --problem " + inf + " --out {out}", "Il1"},
           {"length", "simulate --problem " + length + " --out {out}", "expected 4 numbers"},
           {"range", "simulate --problem " + range + " --out {out}", "kr3"},
           {"zero_step", "simulate --problem " + step + " --out {out}", "simulation.step"},
           {"negative_step", "plan --problem " + neg + " --out {out}", "sample_step"},
           {"controller", "simulate --problem " + ctrl + " --out {out}", "did you mean 'robust'"},
           {"duplicate", "simulate --problem " + dup + " --out {out}", "duplicate key"},
       })
    check(c);
}

TEST(BadInputs, CommandLine) {
  for (const BadInput& c : std::vector<BadInput>{
           {"optimizer", "tune --optimizer LN_BOBYQAA --out {out}", "did you mean 'LN_BOBYQA'"},
           {"controller_option", "simulate --controller pid --out {out}", "--controller"},
           {"zero_dt", "simulate --dt 0 --out {out}", "--dt"},
           {"negative_dt", "simulate --dt -0.001 --out {out}", "--dt"},
           {"nan_option", "simulate --controller robust --rho nan --out {out}", "--rho"},
           {"vector_length", "simulate --controller robust --kp 1,2,3 --out {out}", "--kp"},
           {"nan_vector", "model --q 0,nan,0.5,0", "--q"},
           {"max_evals", "tune --max-evals 0 --out {out}", "--max-evals"},
           {"free", "tune --free kp,rhoo --out {out}", "did you mean 'rho'"},
           {"unknown_flag", "plan --bogus", "bogus"},
       })
    check(c);
}

TEST(BadInputs, DataLogs) {
  const std::string header = "t,q1,q2,q3,q4,tau1,tau2,tau3,tau4\n";
  std::string rows;
  for (int k = 0; k < 100; ++k) rows += std::to_string(0.001 * k) + ",0.1,-1,0.5,0,1,2,-140,0.1\n";
  const std::string nan = write_temp("nan.csv", header + "0,0.1,nan,0.5,0,1,2,-140,0.1\n" + rows);
  const std::string few = write_temp("few.csv", header + "0,0.1,-1,0.5,0,1,2,-140,0.1\n");
  const std::string col = write_temp("col.csv", "t,q1,q2,q3,tau1,tau2,tau3,tau4\n0,1,2,3,4,5,6,7\n");
  const std::string time = write_temp("time.csv", header + rows + "0.05,0.1,-1,0.5,0,1,2,-140,0.1\n");
  const std::string junk = write_temp("junk.csv", std::string("\0\x01\x02\xff", 4));
  std::string still_rows;  // 2 s without motion: enough samples, nothing excited
  for (int k = 0; k < 2000; ++k) still_rows += std::to_string(0.001 * k) + ",0.1,-1,0.5,0,1,2,-140,0.1\n";
  const std::string still = write_temp("still.csv", header + still_rows);
  const std::string twice = write_temp("twice.csv", "t,q1,q2,q3,q4,tau1,tau2,tau3,tau4,q1\n0,0,0,0,0,0,0,0,0,0\n");
  std::string glitch_rows;  // a 0.05 rad glitch on q1 at sample 50, line 52 of the file
  for (int k = 0; k < 100; ++k)
    glitch_rows += std::to_string(0.001 * k) + (k == 50 ? ",0.15" : ",0.1") + ",-1,0.5,0,1,2,-140,0.1\n";
  const std::string glitch = write_temp("glitch.csv", header + glitch_rows);
  for (const BadInput& c : std::vector<BadInput>{
           {"log_nan", "identify --data " + nan + " --out {out}", "column 'q2'"},
           {"log_few", "identify --data " + few + " --out {out}", "too few"},
           {"log_column", "identify --data " + col + " --out {out}", "missing column 'q4'"},
           {"log_time", "identify --data " + time + " --out {out}", "column 't' = 0.05: time must increase (previous row: 0.099000)"},
           {"log_junk", "identify --data " + junk + " --out {out}", "junk.csv"},
           {"log_missing", "identify --data /nonexistent.csv --out {out}", "cannot open"},
           {"log_still", "identify --data " + still + " --out {out}", "do not excite"},
           {"log_twice", "identify --data " + twice + " --out {out}", "appears twice"},
           {"log_glitch", "identify --data " + glitch + " --out {out}", "glitch.csv:52: column 'q1': the position 0.15"},
           {"model_missing", "model --q 0,0,0.5,0 --model /nonexistent.yaml", "cannot open"},
           {"model_of_problem", "simulate --model /nonexistent.yaml --out {out}",
            "; the controller model must be nominal, exact, or a model file written by 'robotune identify' "
            "(controller.model of <seed>)"},
           {"gains_missing", "simulate --gains /nonexistent.yaml --out {out}", "cannot open"},
       })
    check(c);
}

TEST(BadInputs, FuzzRegressions) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(ROBOTUNE_SOURCE_DIR "/tests/bad_inputs")) {
    const std::string path = e.path().string();
    const std::string name = e.path().filename().string();
    const bool csv = e.path().extension() == ".csv", gains = name.rfind("gains_", 0) == 0,
               robot = e.path().extension() == ".urdf";
    check({"fuzz_" + std::to_string(n++),
           csv     ? "identify --data " + path + " --out {out}"
           : gains ? "simulate --gains " + path + " --out {out}"
           : robot ? "model --robot " + path + " --q 0,0,0,0"
                   : "plan --problem " + path + " --out {out}",
           name});
  }
  EXPECT_GT(n, 0);  // an empty corpus would make this replay pass vacuously
}

}  // namespace
}  // namespace robotune
