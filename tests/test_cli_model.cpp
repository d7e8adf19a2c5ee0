// robotune model / ik through the CLI: JSON output against the library, and exit status 2
// with a message naming the line and key for bad problem files.

#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "robotune/model/scara.hpp"
#include "robotune/problem/load_problem.hpp"
#include "support/run_command.hpp"
#include "support/text_edit.hpp"

namespace robotune {
namespace {

using testing::cli;
using testing::run_command;

std::string csv(const Vec4& v) {
  std::ostringstream s;
  s.precision(17);
  s << v(0) << "," << v(1) << "," << v(2) << "," << v(3);
  return s.str();
}

TEST(CliModel, JsonAgreesWithAnIndependentEvaluation) {
  const Problem problem = seed_problem();
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-1, 1);
  for (double payload : {0.0, 5.0}) {
    const Vec4 q(0.3 * u(rng), -0.5 + 0.3 * u(rng), 0.5 + 0.2 * u(rng), u(rng));
    const Vec4 qd(u(rng), u(rng), u(rng), u(rng)), qdd(u(rng), u(rng), u(rng), u(rng));
    const auto r = run_command(cli() + " model --q " + csv(q) + " --qd " + csv(qd) +
                               " --qdd " + csv(qdd) + " --payload " + std::to_string(payload));
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    // Independent: b33 = m34 + kr3² Im3 and g3 = −m34 g0 by hand from spec §4.
    const double m34 = 10.0 + payload;
    EXPECT_NEAR(j["B"][2][2].get<double>(), m34 + 2500 * 0.01, 1e-12);
    EXPECT_NEAR(j["g"][2].get<double>(), -m34 * 9.81, 1e-12);
    const auto model = ScaraModel<double>::from_physical(problem.robot.scara, payload,
                                                         problem.robot.limits);
    const Vec4 tau = model.inverse_dynamics(q, qd, qdd);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(j["tau"][i].get<double>(), tau(i), 1e-12);
    for (const char* key : {"x", "J", "Jdot", "B", "C", "g", "F", "n", "tau"})
      EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_EQ(j["F"].size(), 4u);
    EXPECT_EQ(j["F"][0].size(), 4u);
  }
}

TEST(CliModel, BadOptionsExitTwo) {
  EXPECT_EQ(run_command(cli() + " model --q 1,2,3").status, 2);
  EXPECT_EQ(run_command(cli() + " model --q a,b,c,d").status, 2);
  EXPECT_EQ(run_command(cli() + " model").status, 2);
  EXPECT_EQ(run_command(cli() + " nosuchcommand").status, 2);
  EXPECT_EQ(run_command(cli() + " model --q 0,0,0.5,0 --problem /nonexistent.yaml").status, 2);
  EXPECT_EQ(run_command(cli() + " --help").status, 0);
  EXPECT_EQ(run_command(cli() + " model --help").status, 0);
}

TEST(CliModel, BadProblemFilesExitTwoNamingLineAndKey) {
  const std::string seed(seed_problem_text());
  struct Case {
    std::string from, to, key;
  };
  for (const Case& c : {Case{"ml1: 25.0", "mll1: 25.0", "mll1"},
                        Case{"ml2: 25.0", "ml2: abc", "ml2"},
                        Case{"ml3: 10.0", "ml3: -3", "ml3"}}) {
    const std::string text = testing::replace_once(seed, c.from, c.to);
    const std::string path = testing::write_temp("bad_" + c.key + ".yaml", text);
    const auto r = run_command(cli() + " model --q 0,0,0.5,0 --problem " + path);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find(path + ":" + std::to_string(testing::line_of(text, c.to)) + ":"),
              std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.key), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
}

TEST(CliIk, SolutionsInsideTheLimitsOrTheLimitThatExcludes) {
  auto r = run_command(cli() + " ik --x 0,-0.8,0.5,0");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["solutions"].size(), 1u);
  EXPECT_LT(j["solutions"][0][1].get<double>(), 0.0);
  r = run_command(cli() + " ik --x 0.5,0,0.9,0");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("d3"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace robotune
