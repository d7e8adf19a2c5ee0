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

// The seed SCARA's model written out from spec §1 and §4 (B, C, F, g and the kinematics),
// with the seed's physical parameters: independent of the library's closed forms.
struct SpecScara {
  double d0 = 1.0, a1 = 0.5, a2 = 0.5, l1 = 0.25, l2 = 0.25, ml1 = 25, ml2 = 25, ml3 = 10,
         ml4 = 0, Il1 = 5, Il2 = 5, Il4 = 1, g0 = 9.81;
  double kr[4] = {1, 1, 50, 20}, Im[4] = {1e-4, 1e-4, 0.01, 0.005}, Fm[4] = {1e-4, 1e-4, 0.01, 0.005};
  double payload = 0;

  Matrix<double, 4> B(const Vec4& q) const {
    const double c2 = std::cos(q(1)), m34 = ml3 + ml4 + payload;
    Matrix<double, 4> b = Matrix<double, 4>::Zero();
    b(0, 0) = Il1 + Il2 + Il4 + Im[0] * kr[0] * kr[0] + Im[1] + Im[2] + Im[3] + ml1 * l1 * l1 +
              ml2 * (a1 * a1 + l2 * l2 + 2 * a1 * l2 * c2) + m34 * (a1 * a1 + a2 * a2 + 2 * a1 * a2 * c2);
    b(0, 1) = Il2 + Il4 + Im[1] * kr[1] + Im[2] + Im[3] + ml2 * (l2 * l2 + a1 * l2 * c2) +
              m34 * (a2 * a2 + a1 * a2 * c2);
    b(1, 1) = Il2 + Il4 + Im[1] * kr[1] * kr[1] + Im[2] + Im[3] + ml2 * l2 * l2 + m34 * a2 * a2;
    b(0, 2) = b(1, 2) = -kr[2] * Im[2];
    b(2, 2) = m34 + kr[2] * kr[2] * Im[2];
    b(0, 3) = b(1, 3) = Il4 + kr[3] * Im[3];
    b(3, 3) = Il4 + kr[3] * kr[3] * Im[3];
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < i; ++j) b(i, j) = b(j, i);
    return b;
  }
  Matrix<double, 4> C(const Vec4& q, const Vec4& qd) const {
    const double h = a1 * (ml2 * l2 + (ml3 + ml4 + payload) * a2) * std::sin(q(1));
    Matrix<double, 4> c = Matrix<double, 4>::Zero();
    c(0, 0) = -h * qd(1);
    c(0, 1) = -h * (qd(0) + qd(1));
    c(1, 0) = h * qd(0);
    return c;
  }
  Vec4 g() const { return Vec4(0, 0, -(ml3 + ml4 + payload) * g0, 0); }
  Matrix<double, 4> F() const {
    Matrix<double, 4> f = Matrix<double, 4>::Zero();
    for (int i = 0; i < 4; ++i) f(i, i) = kr[i] * kr[i] * Fm[i];
    return f;
  }
  Vec4 x(const Vec4& q) const {
    return Vec4(a1 * std::cos(q(0)) + a2 * std::cos(q(0) + q(1)),
                a1 * std::sin(q(0)) + a2 * std::sin(q(0) + q(1)), d0 - q(2), q(0) + q(1) + q(3));
  }
};

Matrix<double, 4> matrix_of(const nlohmann::json& j) {
  Matrix<double, 4> m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = j[r][c].get<double>();
  return m;
}
Vec4 vector_of(const nlohmann::json& j) {
  return Vec4(j[0].get<double>(), j[1].get<double>(), j[2].get<double>(), j[3].get<double>());
}

TEST(CliModel, JsonAgreesWithAnIndependentEvaluation) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-1, 1);
  for (double payload : {0.0, 5.0}) {
    const Vec4 q(0.3 * u(rng), -0.5 + 0.3 * u(rng), 0.5 + 0.2 * u(rng), u(rng));
    const Vec4 qd(u(rng), u(rng), u(rng), u(rng)), qdd(u(rng), u(rng), u(rng), u(rng));
    const auto r = run_command(cli() + " model --q " + csv(q) + " --qd " + csv(qd) +
                               " --qdd " + csv(qdd) + " --payload " + std::to_string(payload));
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    for (const char* key : {"x", "J", "Jdot", "B", "C", "g", "F", "n", "tau"})
      ASSERT_TRUE(j.contains(key)) << key;
    SpecScara spec;
    spec.payload = payload;
    const Matrix<double, 4> B = spec.B(q), C = spec.C(q, qd), F = spec.F();
    const Vec4 g = spec.g(), n = C * qd + F * qd + g, tau = B * qdd + n;
    // The JSON prints 17 significant digits; entries are O(10²): 1e-11 absolute is round-off.
    EXPECT_LT((matrix_of(j["B"]) - B).cwiseAbs().maxCoeff(), 1e-11);
    EXPECT_LT((matrix_of(j["C"]) - C).cwiseAbs().maxCoeff(), 1e-11);
    EXPECT_LT((matrix_of(j["F"]) - F).cwiseAbs().maxCoeff(), 1e-11);
    EXPECT_LT((vector_of(j["g"]) - g).cwiseAbs().maxCoeff(), 1e-11);
    EXPECT_LT((vector_of(j["n"]) - n).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT((vector_of(j["tau"]) - tau).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT((vector_of(j["x"]) - spec.x(q)).cwiseAbs().maxCoeff(), 1e-12);
    // J by central differences of the spec's kinematics (error h² x‴/6 ≈ 1e-11).
    for (int c = 0; c < 4; ++c) {
      Vec4 dq = Vec4::Zero();
      dq(c) = 1e-5;
      const Vec4 col = (spec.x(q + dq) - spec.x(q - dq)) / 2e-5;
      for (int row = 0; row < 4; ++row)
        EXPECT_NEAR(j["J"][row][c].get<double>(), col(row), 1e-8) << row << "," << c;
    }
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
