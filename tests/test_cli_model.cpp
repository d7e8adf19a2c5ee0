// robotune model / ik through the CLI: JSON output against the library, and exit status 2
// with a message naming the line and key for bad problem files.

#include <filesystem>
#include <fstream>
#include <random>

#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "robotune/model/scara.hpp"
#include "robotune/problem/load_problem.hpp"
#include "support/json_eigen.hpp"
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

// ---- robotune model --problem P, where P's robot is `file:` a URDF or DH table ----

const std::string kSource = ROBOTUNE_SOURCE_DIR;
const std::string kUrdfProblem = kSource + "/problems/scara_seed_urdf.yaml";

using testing_json::json_matrix;
using testing_json::json_vector;
double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

TEST(CliModelProblemRobotFile, SeedUrdfWithDrivesIsScaraModel) {
  // problems/scara_seed_urdf.yaml: robots/scara_seed.urdf with the seed's motors as drives
  // and the seed's 5 kg plant payload. Its chain must be ScaraModel (the spec §4 closed
  // forms) to 1e-12 relative (issue 12: "the SCARA built as a chain equals ScaraModel to
  // 1e-12"; both sides are exact to a few ulps of O(50) entries).
  const ScaraParameters seed;
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const double payload : {5.0, 0.0}) {
    const ScaraModel<double> scara = ScaraModel<double>::from_physical(seed, payload, JointLimits<4>());
    for (int k = 0; k < 6; ++k) {
      const Vec4 q(1.5 * u(rng), 1.5 * u(rng), 0.6 + 0.3 * u(rng), 3.0 * u(rng));
      const Vec4 qd(2 * u(rng), 2 * u(rng), 2 * u(rng), 2 * u(rng)), qdd(5 * u(rng), 5 * u(rng), 5 * u(rng), 5 * u(rng));
      // payload 5: the problem's plant payload; 0: --payload 0 on the command line.
      const auto r = run_command(cli() + " model --problem " + kUrdfProblem + " --q " + csv(q) + " --qd " + csv(qd) +
                                 " --qdd " + csv(qdd) + (payload == 0.0 ? " --payload 0" : ""));
      ASSERT_EQ(r.status, 0) << r.err;
      const auto j = nlohmann::json::parse(r.out);
      SCOPED_TRACE("payload " + std::to_string(payload) + " state " + std::to_string(k));
      for (const char* key : {"pose", "J", "Jdot_qd", "B", "C", "g", "F", "n", "tau", "warnings"})
        EXPECT_TRUE(j.contains(key)) << key;  // the keys of `model --robot`
      EXPECT_DOUBLE_EQ(j["payload"].get<double>(), payload);
      EXPECT_LT(rel(json_matrix(j["B"]), scara.inertia_matrix(q)), 1e-12);
      EXPECT_LT(rel(json_matrix(j["C"]), scara.coriolis_matrix(q, qd)), 1e-12);
      EXPECT_LT(rel(json_vector(j["g"]), scara.gravity_torque(q)), 1e-12);
      EXPECT_LT(rel(json_matrix(j["F"]), scara.friction_matrix()), 1e-12);
      EXPECT_LT(rel(json_vector(j["tau"]), scara.inverse_dynamics(q, qd, qdd)), 1e-12);
    }
  }
  // Without the drives the same URDF has no motors: B33 is ml3 + ml4 + payload = 15 kg
  // instead of ml3 + ml4 + payload + kr3² Im3 = 40 kg (spec §4), so the drives are what makes
  // it the seed. A robot file carries no payload unless the problem writes plant.payload (the
  // seed's 5 kg is not a default for other robots): then B33 = ml3 + ml4 = 10 kg.
  const std::string robot = "robot:\n  file: " + kSource + "/robots/scara_seed.urdf\n";
  for (const auto& [text, payload] : std::vector<std::pair<std::string, double>>{
           {robot, 0.0}, {robot + "plant:\n  payload: 5.0\n", 5.0}}) {
    const std::string bare = testing::write_temp("bare_urdf_problem.yaml", text);
    const auto r = run_command(cli() + " model --problem " + bare + " --q 0,0,0.5,0");
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_DOUBLE_EQ(j["payload"].get<double>(), payload);
    EXPECT_DOUBLE_EQ(j["B"][2][2].get<double>(), 10.0 + payload);
  }
  // --rigid-body drops the problem's drives too.
  const auto rb = run_command(cli() + " model --problem " + kUrdfProblem + " --q 0,0,0.5,0 --rigid-body");
  ASSERT_EQ(rb.status, 0) << rb.err;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(rb.out)["B"][2][2].get<double>(), 15.0);
  EXPECT_EQ(run_command(cli() + " model --q 0,0,0.5,0 --rigid-body").status, 2);  // the seed SCARA
}

TEST(CliModelProblemRobotFile, DhTableWithDrivesAndTheModelOptionRefused) {
  const std::string path = testing::write_temp(
      "puma_problem.yaml", "robot:\n  file: " + kSource + "/robots/puma560.yaml\n  drives:\n"
                           "    joint1: {viscous: 0.75}\n");
  auto r = run_command(cli() + " model --problem " + path + " --q 0.1,0.2,0.3,0.4,0.5,0.6");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["B"].size(), 6u);
  EXPECT_DOUBLE_EQ(j["F"][0][0].get<double>(), 0.75);  // the drive, not the table's G² B
  // The table's own value on joint 2: G² B = 107.815² · 0.817e-3 (robots.md, Puma link 2).
  EXPECT_NEAR(j["F"][1][1].get<double>(), 107.815 * 107.815 * 0.817e-3, 1e-12);
  r = run_command(cli() + " model --problem " + path + " --model " + path + " --q 0,0,0,0,0,0");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("an identified model of it runs in `simulate --model`"), std::string::npos) << r.err;
}

TEST(CliModelProblemRobotFile, OtherCommandsExitTwoAndSaySo) {
  for (const std::string cmd : {"plan", "clik", "simulate", "identify", "tune", "report", "bench"}) {
    SCOPED_TRACE(cmd);
    const std::string out = ::testing::TempDir() + "robot_file_refused_" + cmd;
    std::string line = cli() + " " + cmd + " --out " + out;
    // bench reads a folder of problems: this one holds the example with a tuning section added.
    if (cmd == "bench") {
      const std::string dir = ::testing::TempDir() + "robot_file_bench/";
      std::filesystem::create_directories(dir);
      std::ofstream(dir + "urdf.yaml") << "robot:\n  file: " << kSource << "/robots/scara_seed.urdf\ntuning:\n  max_evaluations: 2\n";
      line += " --problems " + dir;
    } else {
      line += " --problem " + kUrdfProblem;
    }
    const auto r = run_command(line + " --json");
    EXPECT_EQ(r.status, 2) << r.err;
    if (cmd == "bench") {
      // bench tunes robot files' problems too: this one has no path of its own.
      EXPECT_NE(r.err.find("urdf.yaml: trajectory.waypoints: a problem whose robot is a file writes its own"),
                std::string::npos)
          << r.err;
    } else if (cmd == "tune") {
      EXPECT_NE(r.err.find(kUrdfProblem + " has no tuning section"), std::string::npos) << r.err;
    } else {
      // The main job's stages (and report, which runs them all) run on a robot file; this
      // problem has no path of its own.
      EXPECT_NE(r.err.find(kUrdfProblem + ": trajectory.waypoints: a problem whose robot is a file writes its own"),
                std::string::npos)
          << r.err;
    }
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_FALSE(std::filesystem::exists(out + "/.robotune-" + cmd + ".files")) << "outputs written";
  }
  // ik on a robot file's problem is the chain's numerical IK (the position + yaw task), here at
  // the tool pose of q = (0.3, 0.5, 0.5, 0.2) rounded to 1 mm.
  const auto r = run_command(cli() + " ik --x 0.826,0.506,0.5,1.0 --problem " + kUrdfProblem);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["task"], "position_yaw");
  EXPECT_LT(j["position_error"].get<double>(), 1e-9);
}

TEST(CliModelProblemRobotFile, BadDrivesExitTwoNamingFileLineAndKey) {
  struct Case {
    std::string name, drive, at, expect;
  };
  for (const Case& c : {Case{"unknown_joint", "joint7: {gear_ratio: 2}", "joint7", "robot.drives.joint7: no moving joint"},
                        Case{"negative_inertia", "joint2: {rotor_inertia: -0.5}", "joint2", "robot.drives.joint2.rotor_inertia = '-0.5': must be >= 0"},
                        Case{"zero_gear", "joint3: {gear_ratio: 0}", "joint3", "robot.drives.joint3.gear_ratio = '0': must be non-zero"},
                        Case{"misspelt", "joint1: {gear_ration: 3}", "joint1", "unknown key 'robot.drives.joint1.gear_ration' (did you mean 'gear_ratio'?)"}}) {
    SCOPED_TRACE(c.name);
    const std::string text = "name: bad\nrobot:\n  file: " + kSource + "/robots/scara_seed.urdf\n  drives:\n    " + c.drive + "\n";
    const std::string path = testing::write_temp("bad_drive_" + c.name + ".yaml", text);
    const auto r = run_command(cli() + " model --problem " + path + " --q 0,0,0.5,0");
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find(path + ":" + std::to_string(testing::line_of(text, c.at)) + ":"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
}

}  // namespace
}  // namespace robotune
