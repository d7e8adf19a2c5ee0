// DH tables → SerialChain: the seed SCARA's DH file equals ScaraModel (the spec §4 closed
// forms) to 1e-12; the identities of Lagrangian mechanics on every robots/*.yaml file;
// the Puma 560's inconsistent links load with warnings; bad files fail with messages that
// name the file, the line, the key and the link.

#include <filesystem>
#include <random>

#include <Eigen/Eigenvalues>
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "robotune/model/scara.hpp"
#include "robotune/model/serial_chain.hpp"
#include "robotune/robot/dh_loader.hpp"

namespace robotune {
namespace {

using DynChain = SerialChain<double, Eigen::Dynamic>;
using VX = Eigen::VectorXd;
using MX = Eigen::MatrixXd;

std::string robot_path(const std::string& name) { return std::string(ROBOTUNE_SOURCE_DIR) + "/robots/" + name; }

template <class A, class B>
double rel(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  for (const auto& x : v)
    if (x.find(s) != std::string::npos) return true;
  return false;
}

TEST(DhScara, EqualsScaraModelToRoundOff) {
  const ChainDescription d = load_dh_file(robot_path("scara_seed_dh.yaml"));
  // The seed's link 3 is a point mass and link 4 has inertia without mass.
  EXPECT_EQ(d.warnings.size(), 2u);
  EXPECT_TRUE(contains(d.warnings, "'link3'"));
  EXPECT_TRUE(contains(d.warnings, "'link4'"));
  const SerialChain<double, 4> chain(d);
  const ScaraParameters p;  // the seed values (spec §2), as in the file
  const ScaraModel<double> scara = ScaraModel<double>::from_physical(p, 0.0, JointLimits<4>());
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    Vector<double, 4> q, qd, qdd;
    for (int i = 0; i < 4; ++i) {
      q(i) = 3.0 * u(rng);
      qd(i) = 2.0 * u(rng);
      qdd(i) = 5.0 * u(rng);
    }
    EXPECT_LT(rel(chain.inertia_matrix(q), scara.inertia_matrix(q)), 1e-12);
    EXPECT_LT(rel(chain.coriolis_matrix(q, qd), scara.coriolis_matrix(q, qd)), 1e-12);
    EXPECT_LT(rel(chain.gravity_torque(q), scara.gravity_torque(q)), 1e-12);
    EXPECT_LT(rel(chain.friction_matrix(), scara.friction_matrix()), 1e-12);
    EXPECT_LT(rel(chain.inverse_dynamics(q, qd, qdd), scara.inverse_dynamics(q, qd, qdd)), 1e-12);
    EXPECT_LT(rel(chain.forward_dynamics(q, qd, qdd), scara.forward_dynamics(q, qd, qdd)), 1e-12);
    // Both methods; the ABA with the full rotors' coupling terms (spec §4).
    EXPECT_LT(rel(chain.forward_dynamics_aba(q, qd, qdd), scara.forward_dynamics(q, qd, qdd)), 1e-12);
    EXPECT_LT(rel(chain.forward_dynamics_cholesky(q, qd, qdd), scara.forward_dynamics(q, qd, qdd)), 1e-12);
    const Vector<double, 4> x = scara.forward_kinematics(q);
    EXPECT_LT((chain.tool_pose(q).position - x.head<3>()).norm(), 1e-12);
  }
  // Limits from the file (spec §2).
  EXPECT_DOUBLE_EQ(chain.joint_limits().upper[1], kPi / 4);
  EXPECT_DOUBLE_EQ(chain.joint_limits().effort[2], 700.0);
}

TEST(DhPuma, InconsistentLinksLoadWithWarnings) {
  const ChainDescription d = load_dh_file(robot_path("puma560.yaml"));
  ASSERT_EQ(d.joints.size(), 6u);
  EXPECT_TRUE(contains(d.warnings, "'link1'"));
  EXPECT_TRUE(contains(d.warnings, "'link3'"));
  EXPECT_TRUE(contains(d.warnings, "triangle inequality"));
  // Friction referred to the link (robots.md): G² B and |G| Tc, Tc asymmetric.
  EXPECT_NEAR(d.joints[0].friction.viscous, 62.6111 * 62.6111 * 1.48e-3, 1e-12);
  EXPECT_NEAR(d.joints[0].friction.coulomb, 62.6111 * 0.395, 1e-12);
  EXPECT_NEAR(d.joints[0].friction.coulomb_negative, 62.6111 * 0.435, 1e-12);
  const DynChain chain(d);
  // Armature only: B(q) − the rigid-body B is G² Jm on the diagonal.
  DynChain bare = chain;
  for (int i = 0; i < 6; ++i) bare.mutable_joint(i).rotor_inertia = 0.0;
  const VX q = VX::Constant(6, 0.3);
  const MX dB = chain.inertia_matrix(q) - bare.inertia_matrix(q);
  for (int i = 0; i < 6; ++i) {
    const double G = d.joints[i].motor.gear_ratio;
    for (int j = 0; j < 6; ++j) EXPECT_NEAR(dB(i, j), i == j ? G * G * d.joints[i].motor.rotor_inertia : 0.0, 1e-12);
  }
  // Smoothed Coulomb friction: F_c+ at q̇ ≫ w, −F_c− at q̇ ≪ −w.
  const VX fpos = chain.friction_torque<double>(VX::Constant(6, 1.0)), fneg = chain.friction_torque<double>(VX::Constant(6, -1.0));
  EXPECT_NEAR(fpos(0), d.joints[0].friction.viscous + d.joints[0].friction.coulomb, 1e-9);
  EXPECT_NEAR(fneg(0), -d.joints[0].friction.viscous - d.joints[0].friction.coulomb_negative, 1e-9);
  EXPECT_DOUBLE_EQ(d.joints[0].friction.coulomb_width, kCoulombWidth);  // the file gives none
}

TEST(DhTable, CoulombWidthIsTheJointsAndItsRegressorsToo) {
  // friction: {coulomb: [c+, c−], coulomb_width: w}: at q̇ = w/2 the sign is tanh(1/2), not
  // the default width's 1; the regressor's Coulomb columns take the same width (Y π = τ).
  const std::string table =
      "convention: standard\n"
      "links:\n"
      "  - {joint: revolute, a: 0.4, alpha: 0, d: 0, mass: 2, com: [-0.2, 0, 0], inertia: [0.01, 0.02, 0.02, 0, 0, 0],\n"
      "     friction: {viscous: 0.3, coulomb: [0.5, 0.9], coulomb_width: 0.08}}\n"
      "  - {joint: revolute, a: 0.3, alpha: 0, d: 0, mass: 1, com: [-0.1, 0, 0], inertia: [0.01, 0.01, 0.01, 0, 0, 0],\n"
      "     friction: {coulomb: 0.4}}\n";
  const ChainDescription d = parse_dh(table, "width.yaml");
  EXPECT_DOUBLE_EQ(d.joints[0].friction.coulomb_width, 0.08);
  EXPECT_DOUBLE_EQ(d.joints[1].friction.coulomb_width, kCoulombWidth);
  const DynChain chain(d);
  const double t = std::tanh(0.5);
  const VX f = chain.friction_torque<double>((VX(2) << 0.04, -0.04).finished());
  EXPECT_NEAR(f(0), 0.3 * 0.04 + 0.5 * (0.5 + 0.9) * t + 0.5 * (0.5 - 0.9) * t * t, 1e-12);
  EXPECT_NEAR(f(1), -0.4 * std::tanh(40.0), 1e-12);
  const VX q = (VX(2) << 0.3, -0.7).finished(), qdd = (VX(2) << 1.0, -2.0).finished();
  for (double v : {0.01, -0.03, 0.08, 0.5}) {
    const VX qd = (VX(2) << v, -v).finished();
    EXPECT_NEAR((chain.regressor<double>(q, qd, qdd) * chain.parameters() - chain.inverse_dynamics(q, qd, qdd)).norm(), 0.0, 1e-12) << v;
  }
  // A description built in code is checked by the chain itself.
  ChainDescription zero = d;
  zero.joints[0].friction.coulomb_width = 0.0;
  try {
    DynChain bad(zero);
    ADD_FAILURE() << "a zero width was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("coulomb_width = 0"), std::string::npos) << e.what();
  }
  for (const char* bad : {"0", "-0.1", "sticky"}) {
    std::string text = table;
    text.replace(text.find("0.08"), 4, bad);
    try {
      parse_dh(text, "width.yaml");
      ADD_FAILURE() << bad << " was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("coulomb_width"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("width.yaml:4"), std::string::npos) << e.what();
    }
  }
}

// The identities on every DH file shipped in robots/.
class EveryDhFile : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryDhFile, Identities) {
  const DynChain chain(load_dh_file(robot_path(GetParam())));
  const int n = chain.dof();
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto rnd = [&](double s) {
    VX v(n);
    for (int i = 0; i < n; ++i) v(i) = s * u(rng);
    return v;
  };
  const double h = 1e-6;
  for (int k = 0; k < 20; ++k) {
    const VX q = rnd(3.0), qd = rnd(2.0), qdd = rnd(5.0);
    const MX B = chain.inertia_matrix(q);
    EXPECT_LT((B - B.transpose()).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<MX>(B).eigenvalues().minCoeff(), 0.0);
    // Ḃ − 2C skew with Ḃ by central differences (error ~1e-10 relative).
    const MX Bdot = (chain.inertia_matrix<double>(q + h * qd) - chain.inertia_matrix<double>(q - h * qd)) / (2 * h);
    const MX Nm = Bdot - 2.0 * chain.coriolis_matrix(q, qd);
    EXPECT_LT((Nm + Nm.transpose()).cwiseAbs().maxCoeff() / std::max(1.0, Bdot.cwiseAbs().maxCoeff()), 1e-7);
    // Forward ∘ inverse dynamics = identity.
    const VX tau = chain.inverse_dynamics(q, qd, qdd);
    EXPECT_LT((chain.forward_dynamics(q, qd, tau) - qdd).cwiseAbs().maxCoeff(), 1e-8);
    // Power balance: d(T + U)/dt = q̇ᵀ (τ − τ_f) along q̈.
    auto E = [&](double t) {
      const VX qt = q + t * qd + 0.5 * t * t * qdd, qdt = qd + t * qdd;
      return chain.kinetic_energy(qt, qdt) + chain.potential_energy(qt);
    };
    const double power = qd.dot(tau - chain.friction_torque(qd));
    EXPECT_NEAR((E(h) - E(-h)) / (2 * h), power, 1e-6 * std::max(1.0, std::abs(power)));
  }
  // Jet derivatives of τ against central differences.
  using Jet = ceres::Jet<double, 1>;
  const VX q = rnd(2.0), qd = rnd(1.0), qdd = rnd(1.0);
  for (int i = 0; i < n; ++i) {
    Eigen::Matrix<Jet, Eigen::Dynamic, 1> qj = q.cast<Jet>();
    qj(i).v(0) = 1.0;
    const auto tj = chain.inverse_dynamics<Jet>(qj, qd.cast<Jet>(), qdd.cast<Jet>());
    VX e = VX::Zero(n);
    e(i) = h;
    const VX fd = (chain.inverse_dynamics<double>(q + e, qd, qdd) - chain.inverse_dynamics<double>(q - e, qd, qdd)) / (2 * h);
    for (int r = 0; r < n; ++r) EXPECT_NEAR(tj(r).v(0), fd(r), 1e-6 * std::max(1.0, std::abs(fd(r))));
  }
}

std::vector<std::string> dh_files() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(std::string(ROBOTUNE_SOURCE_DIR) + "/robots")) {
    if (e.path().extension() == ".yaml") out.push_back(e.path().filename().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

INSTANTIATE_TEST_SUITE_P(Robots, EveryDhFile, ::testing::ValuesIn(dh_files()),
                         [](const auto& info) {
                           std::string s = info.param.substr(0, info.param.size() - 5);
                           for (char& c : s) if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return s;
                         });

TEST(DhFilesShipped, AtLeastTheSeedAndThePuma) {
  const auto files = dh_files();
  EXPECT_NE(std::find(files.begin(), files.end(), "scara_seed_dh.yaml"), files.end());
  EXPECT_NE(std::find(files.begin(), files.end(), "puma560.yaml"), files.end());
}

// ---- bad files: each names the file, the line, the key and what is wrong

std::string error_of(const std::string& text) {
  try {
    parse_dh(text, "bad.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

const char* kHead = "convention: standard\nlinks:\n";

TEST(DhBadFiles, FailClearly) {
  struct Case {
    std::string body, expect[3];
  };
  const std::vector<Case> cases = {
      {"  - {a: 0, mass: -1}\n", {"bad.yaml:3", "mass", "'link1'"}},
      {"  - {name: upper, a: 0, mass: 1, inertia: [1, 1, -1, 0, 0, 0]}\n", {"bad.yaml:3", "'upper'", "positive semi-definite"}},
      {"  - {a: 0, inertia: [1, 1, 1]}\n", {"bad.yaml:3", "inertia", "3"}},
      {"  - {a: 0, joint: spherical}\n", {"bad.yaml:3", "joint", "spherical"}},
      {"  - {a: 0, mas: 1}\n", {"bad.yaml:3", "mas", "mass"}},
      {"  - {a: 0, limits: {lower: 1, upper: 0}}\n", {"bad.yaml:3", "upper", "lower"}},
      {"  - {a: 0, motor: {gear_ratio: 0}}\n", {"bad.yaml:3", "gear_ratio", "non-zero"}},
      {"  - {a: 0, motor: {rotor_inertia: -1}}\n", {"bad.yaml:3", "rotor_inertia", "-1"}},
      {"  - {a: nope}\n", {"bad.yaml:3", "a", "nope"}},
      {"  - {a: 0, friction: {viscous: -2}}\n", {"bad.yaml:3", "viscous", "-2"}},
  };
  for (const auto& c : cases) {
    const std::string msg = error_of(std::string(kHead) + c.body);
    ASSERT_FALSE(msg.empty()) << c.body;
    for (const auto& e : c.expect) EXPECT_NE(msg.find(e), std::string::npos) << "'" << e << "' not in: " << msg;
  }
  EXPECT_NE(error_of("links:\n  - {a: 0}\n").find("convention"), std::string::npos);
  EXPECT_NE(error_of("convention: standard\nlinks: []\n").find("no link"), std::string::npos);
  EXPECT_NE(error_of("convention: standard\nlinks: [\n").find("bad.yaml:"), std::string::npos);
  EXPECT_TRUE(error_of(std::string(kHead) + "  - {a: 0, mass: 1, inertia: [1, 1, 5, 0, 0, 0]}\n").empty());
  EXPECT_TRUE(contains(parse_dh(std::string(kHead) + "  - {a: 0, mass: 1, inertia: [1, 1, 5, 0, 0, 0]}\n", "w.yaml").warnings,
                       "triangle inequality"));
  try {
    load_dh_file("/nonexistent/robot.yaml");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.yaml"), std::string::npos);
  }
}

TEST(DhConventions, ModifiedAndStandardGiveTheSameRobot) {
  // A 2-link planar arm (a = 1, 0.8) written in both conventions: same FK and dynamics
  // (closed form of the planar 2R arm's tip: x = a1 c1 + a2 c12, y = a1 s1 + a2 s12).
  const std::string std_dh =
      "convention: standard\nlinks:\n"
      "  - {a: 1.0, mass: 2, com: [-0.5, 0, 0], inertia: [0.1, 0.2, 0.2, 0, 0, 0]}\n"
      "  - {a: 0.8, mass: 1, com: [-0.4, 0, 0], inertia: [0.1, 0.1, 0.1, 0, 0, 0]}\n";
  const std::string mod_dh =
      "convention: modified\ntool: {xyz: [0.8, 0, 0]}\nlinks:\n"
      "  - {a: 0.0, mass: 2, com: [0.5, 0, 0], inertia: [0.1, 0.2, 0.2, 0, 0, 0]}\n"
      "  - {a: 1.0, mass: 1, com: [0.4, 0, 0], inertia: [0.1, 0.1, 0.1, 0, 0, 0]}\n";
  const SerialChain<double, 2> s(parse_dh(std_dh, "s")), m(parse_dh(mod_dh, "m"));
  const Vector<double, 2> q(0.4, -1.1), qd(0.7, 0.3), qdd(-0.2, 1.5);
  const auto ps = s.tool_pose(q), pm = m.tool_pose(q);
  EXPECT_NEAR(ps.position.x(), std::cos(0.4) + 0.8 * std::cos(-0.7), 1e-14);
  EXPECT_NEAR(ps.position.y(), std::sin(0.4) + 0.8 * std::sin(-0.7), 1e-14);
  EXPECT_LT((ps.position - pm.position).norm(), 1e-14);
  EXPECT_LT((ps.rotation - pm.rotation).norm(), 1e-14);
  EXPECT_LT((s.inverse_dynamics(q, qd, qdd) - m.inverse_dynamics(q, qd, qdd)).norm(), 1e-12);
}

}  // namespace
}  // namespace robotune
