// Problem files: the seed parses to the spec's numbers, and each class of bad input is an
// error that names the file, line, key and value.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "robotune/types.hpp"
#include "robotune/error.hpp"
#include "io/yaml_reader.hpp"
#include "robotune/model/serial_chain.hpp"
#include "robotune/problem/load_problem.hpp"
#include "support/problem_error.hpp"
#include "support/text_edit.hpp"

namespace robotune {
namespace {

using testing::line_of;
using testing::replace_once;

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string seed_text() { return std::string(seed_problem_text()); }

// The message of the robotune::Error that parsing `text` throws ("" if none).
std::string parse_error(const std::string& text) { return testing::problem_parse_error(text, "bad.yaml"); }

TEST(ProblemFile, SeedHasTheSpecNumbers) {
  const Problem p = seed_problem();
  EXPECT_EQ(p.robot.type, "scara");
  EXPECT_EQ(p.robot.scara.ml1, 25.0);
  EXPECT_EQ(p.robot.scara.kr[2], 50.0);
  EXPECT_EQ(p.robot.scara.Im[3], 0.005);
  // pi expressions evaluated in double: within gtest's 4 ULPs of the same constant.
  EXPECT_DOUBLE_EQ(p.robot.limits.lower[0], -kPi / 2);
  EXPECT_DOUBLE_EQ(p.robot.limits.upper[1], kPi / 4);
  EXPECT_DOUBLE_EQ(p.robot.limits.lower[3], -2 * kPi);
  EXPECT_EQ(p.robot.limits.effort[2], 700.0);
  EXPECT_EQ(p.plant_payload, 5.0);
  EXPECT_EQ(p.controller_model_payload, 0.0);
  ASSERT_EQ(p.trajectory.waypoints.size(), 5u);
  EXPECT_EQ(p.trajectory.waypoints[2].position(0), 0.5);
  EXPECT_EQ(p.trajectory.waypoints[3].time, 3.4);
  EXPECT_EQ(p.controller.kp(0), 100.0);
  EXPECT_EQ(p.clik.kp(3), 2500.0);
}

TEST(ProblemFile, EmbeddedSeedIsTheShippedFile) {
  std::ifstream in(ROBOTUNE_SOURCE_DIR "/problems/scara_seed.yaml", std::ios::binary);
  ASSERT_TRUE(in) << "cannot open the shipped seed file";
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string embedded(seed_problem_text());
  ASSERT_FALSE(file.empty());
  EXPECT_EQ(embedded.size(), file.size());
  EXPECT_TRUE(embedded == file) << "the binary embeds a different seed problem than problems/scara_seed.yaml";
}

TEST(ProblemFile, MisspeltKeyNamesLineKeyAndSuggestion) {
  const std::string text = replace_once(seed_text(), "ml1: 25.0", "mll1: 25.0");
  const std::string msg = parse_error(text);
  EXPECT_NE(msg.find("bad.yaml:" + std::to_string(line_of(text, "mll1"))), std::string::npos)
      << msg;
  EXPECT_NE(msg.find("robot.parameters.mll1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'ml1'"), std::string::npos) << msg;
}

TEST(ProblemFile, MassThatIsNotANumber) {
  const std::string text = replace_once(seed_text(), "ml2: 25.0", "ml2: heavy");
  const std::string msg = parse_error(text);
  EXPECT_NE(msg.find(":" + std::to_string(line_of(text, "ml2: heavy")) + ":"),
            std::string::npos) << msg;
  EXPECT_NE(msg.find("robot.parameters.ml2 = 'heavy'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected a number"), std::string::npos) << msg;
}

TEST(ProblemFile, NegativeMass) {
  const std::string text = replace_once(seed_text(), "ml3: 10.0", "ml3: -10.0");
  const std::string msg = parse_error(text);
  EXPECT_NE(msg.find(":" + std::to_string(line_of(text, "ml3: -10")) + ":"),
            std::string::npos) << msg;
  EXPECT_NE(msg.find("robot.parameters.ml3 = '-10.0'"), std::string::npos) << msg;
  EXPECT_NE(msg.find(">= 0"), std::string::npos) << msg;
}

TEST(ProblemFile, NegativeInertia) {
  const std::string msg = parse_error(replace_once(seed_text(), "Il2: 5.0", "Il2: -1"));
  EXPECT_NE(msg.find("Il2"), std::string::npos) << msg;
}

TEST(ProblemFile, LowerLimitAboveUpper) {
  const std::string text =
      replace_once(seed_text(), "lower: [-pi/2, -pi/2, 0.25", "lower: [-pi/2, -pi/2, 1.5");
  const std::string msg = parse_error(text);
  EXPECT_NE(msg.find("joint 3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("joint_limits.lower"), std::string::npos) << msg;
}

TEST(ProblemFile, MissingValue) {
  const std::string msg = parse_error(replace_once(seed_text(), "    Il4: 1.0", ""));
  EXPECT_NE(msg.find("robot.parameters.Il4: missing value"), std::string::npos) << msg;
}

TEST(ProblemFile, WrongTypes) {
  EXPECT_NE(parse_error(replace_once(seed_text(), "effort_limits: [100, 60, 700, 10]",
                                     "effort_limits: 100"))
                .find("expected a list"),
            std::string::npos);
  EXPECT_NE(parse_error(replace_once(seed_text(), "effort_limits: [100, 60, 700, 10]",
                                     "effort_limits: [100, 60, 700]"))
                .find("expected 4 numbers, got 3"),
            std::string::npos);
  EXPECT_NE(parse_error(replace_once(seed_text(), "kp: 100 ", "kp: [1, 2] "))
                .find("expected 4 numbers"),
            std::string::npos);
  EXPECT_NE(parse_error(replace_once(seed_text(), "saturate: true", "saturate: maybe"))
                .find("expected true or false"),
            std::string::npos);
}

TEST(ProblemFile, UnknownSectionAndRobotType) {
  EXPECT_NE(parse_error(replace_once(seed_text(), "clik:", "clikk:")).find("did you mean 'clik'"),
            std::string::npos);
  const std::string msg = parse_error(replace_once(seed_text(), "type: scara", "type: puma"));
  EXPECT_NE(msg.find("robot.type = 'puma'"), std::string::npos) << msg;
}

TEST(ProblemFile, ClosedSetsParseOnceIntoTheirEnumsAndNameTheirChoices) {
  // Each closed set is read as its enum; a name outside it names key, value and the choices.
  std::string text = replace_once(seed_text(), "integrator: rk4", "integrator: dopri5");
  text = replace_once(text, "on_joint_limit: record", "on_joint_limit: stop");
  text = replace_once(text, "aggregate: mean", "aggregate: worst");
  text = replace_once(text, "constraint: penalty", "constraint: inequality");
  text = replace_once(text, "gradient: exact", "gradient: finite-difference");
  const Problem p = parse_problem(text, "closed_sets.yaml");
  EXPECT_EQ(p.simulation.integrator, Integrator::kDopri5);
  EXPECT_EQ(p.simulation.on_joint_limit, JointLimitAction::kStop);
  EXPECT_EQ(p.tuning.aggregate, ScenarioAggregate::kWorst);
  EXPECT_EQ(p.tuning.constraint, TuningConstraint::kInequality);
  EXPECT_EQ(p.tuning.gradient, GradientMethod::kFiniteDifference);
  EXPECT_EQ(p.identification.loss, RobustLoss::kNone);
  EXPECT_EQ(parse_problem(seed_text() + "\nidentification:\n  loss: cauchy\n", "loss.yaml").identification.loss,
            RobustLoss::kCauchy);
  const std::string loss = parse_error(seed_text() + "\nidentification:\n  loss: l1\n");
  EXPECT_NE(loss.find("identification.loss = 'l1': expected one of: none huber cauchy"), std::string::npos) << loss;
  const std::string integrator = parse_error(replace_once(seed_text(), "integrator: rk4", "integrator: rk5"));
  EXPECT_NE(integrator.find("simulation.integrator = 'rk5': expected one of: rk4 dopri5 (did you mean 'rk4'?)"),
            std::string::npos)
      << integrator;
  const std::string aggregate = parse_error(replace_once(seed_text(), "aggregate: mean", "aggregate: max"));
  EXPECT_NE(aggregate.find("tuning.aggregate = 'max': expected one of: mean worst"), std::string::npos) << aggregate;
  // The controller, the setpoint source, the CLIK method, the path space and the excitation
  // are enums too; `path` is a setpoint source of joint-space paths, not a choice.
  text = replace_once(seed_text(), "type: robust ", "type: inverse-dynamics ");
  text = replace_once(text, "setpoints: clik ", "setpoints: ik ");
  text = replace_once(text, "method: inverse ", "method: transpose ");
  text += "\nidentification:\n  excitation: seed\n";
  const Problem q = parse_problem(text, "closed_sets.yaml");
  EXPECT_EQ(q.controller.type, ControllerType::kInverseDynamics);
  EXPECT_EQ(q.controller.setpoints, SetpointSource::kIk);
  EXPECT_EQ(q.clik.method, ClikMethod::kTranspose);
  EXPECT_EQ(q.tuning.controller, ControllerType::kRobust);
  EXPECT_EQ(q.identification.excitation, ExcitationKind::kSeed);
  EXPECT_EQ(q.trajectory.space, PathSpace::kOperational);
  const std::string controller = parse_error(replace_once(seed_text(), "type: robust ", "type: sliding "));
  EXPECT_NE(controller.find("controller.type = 'sliding': expected one of: pd-gravity inverse-dynamics robust"),
            std::string::npos)
      << controller;
  const std::string tuned = parse_error(replace_once(seed_text(), "  controller: robust", "  controller: robustt"));
  EXPECT_NE(tuned.find("tuning.controller = 'robustt': expected one of: pd-gravity inverse-dynamics robust (did you "
                       "mean 'robust'?)"),
            std::string::npos)
      << tuned;
  const std::string path = parse_error(replace_once(seed_text(), "setpoints: clik ", "setpoints: path "));
  EXPECT_NE(path.find("controller.setpoints = 'path': expected one of: clik ik"), std::string::npos) << path;
  const std::string space = parse_error(replace_once(seed_text(), "space: operational", "space: task"));
  EXPECT_NE(space.find("trajectory.space = 'task': expected one of: operational joint"), std::string::npos) << space;
  EXPECT_EQ(parse_controller_type("robust"), ControllerType::kRobust);
  EXPECT_STREQ(controller_type_name(ControllerType::kPdGravity), "pd-gravity");
  EXPECT_THROW(parse_controller_type("Robust"), Error);
  // The names round-trip through one table.
  for (const std::string& name : choice_names<GradientMethod>())
    EXPECT_EQ(choice_name(parse_choice<GradientMethod>(name, "gradient")), name);
  EXPECT_THROW(parse_choice<GradientMethod>("exactly", "--gradient"), Error);
}

TEST(ProblemFile, SyntaxErrorEmptyAndNonFinite) {
  EXPECT_NE(parse_error("robot: [1, 2\n").find("bad.yaml:"), std::string::npos);
  EXPECT_NE(parse_error("").find("empty"), std::string::npos);
  EXPECT_NE(parse_error(replace_once(seed_text(), "ml1: 25.0", "ml1: .nan")).find("ml1"),
            std::string::npos);
  EXPECT_NE(parse_error(replace_once(seed_text(), "ml1: 25.0", "ml1: 1e999")).find("finite"),
            std::string::npos);
}

TEST(ProblemFile, ExpressionsOfPiAndTheirDepthLimit) {
  double v = 0;
  EXPECT_TRUE(parse_number("-pi/2", v));
  EXPECT_DOUBLE_EQ(v, -kPi / 2);
  EXPECT_TRUE(parse_number("2*(pi - 1)", v));
  EXPECT_DOUBLE_EQ(v, 2 * (kPi - 1));
  EXPECT_FALSE(parse_number("pi pi", v));
  EXPECT_FALSE(parse_number(std::string(100000, '(') + "1", v));  // no stack exhaustion
  EXPECT_FALSE(parse_number(std::string(100000, '-') + "1", v));
  const std::string msg =
      parse_error(replace_once(seed_text(), "ml1: 25.0", "ml1: " + std::string(5000, '(') + "1"));
  EXPECT_NE(msg.find("expected a number"), std::string::npos) << msg.substr(0, 200);
}

TEST(ProblemFile, MissingFileIsAnError) {
  EXPECT_THROW(load_problem("/nonexistent/problem.yaml"), Error);
}

// ---- robot: {file, base, tip, drives} (issue 12 item 3, issue 13 item 1) ----

const std::string kRobotsDir = std::string(ROBOTUNE_SOURCE_DIR) + "/robots/";

// A problem whose robot is the seed SCARA's URDF with drive data; `drives` is the text of
// the drives map (indented by four spaces).
std::string urdf_problem(const std::string& drives, const std::string& extra = "") {
  return "name: urdf_robot\nrobot:\n  file: " + kRobotsDir + "scara_seed.urdf\n" + extra +
         "  drives:\n" + drives;
}

TEST(ProblemRobotFile, LoadsTheShippedExampleWithItsDrives) {
  const Problem p = load_problem(std::string(ROBOTUNE_SOURCE_DIR) + "/problems/scara_seed_urdf.yaml");
  ASSERT_TRUE(p.robot.file.has_value());
  EXPECT_EQ(p.robot.type, "chain");
  const RobotFile& f = *p.robot.file;
  // The path is resolved against the problem file's folder (../robots/scara_seed.urdf).
  EXPECT_EQ(f.path, std::string(ROBOTUNE_SOURCE_DIR) + "/robots/scara_seed.urdf");
  ASSERT_EQ(f.chain.joints.size(), 4u);
  ASSERT_EQ(f.drives.size(), 4u);
  // The seed's motors (spec §2) on the joints: kr, Im, the full rotor model, F = kr² Fm.
  const double kr[4] = {1, 1, 50, 20}, Im[4] = {1e-4, 1e-4, 0.01, 0.005}, Fm[4] = {1e-4, 1e-4, 0.01, 0.005};
  for (int i = 0; i < 4; ++i) {
    const JointDescription& j = f.chain.joints[static_cast<std::size_t>(i)];
    EXPECT_EQ(j.name, "joint" + std::to_string(i + 1));
    EXPECT_DOUBLE_EQ(j.motor.gear_ratio, kr[i]);
    EXPECT_DOUBLE_EQ(j.motor.rotor_inertia, Im[i]);
    EXPECT_FALSE(j.motor.armature_only);
    EXPECT_DOUBLE_EQ(j.friction.viscous, kr[i] * kr[i] * Fm[i]);
  }
  EXPECT_DOUBLE_EQ(p.plant_payload, 5.0);
  // Everything built for the SCARA refuses it, naming the file and the line of robot.file.
  try {
    plant_model(p);
    ADD_FAILURE() << "plant_model accepted a robot file";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("scara_seed_urdf.yaml:14: robot.file"), std::string::npos) << msg;
    EXPECT_NE(msg.find("this command does not take a robot file yet"), std::string::npos) << msg;
  }
  EXPECT_THROW(nominal_model(p), Error);
  EXPECT_THROW(require_scara_robot(p), Error);
  EXPECT_NO_THROW(require_scara_robot(seed_problem()));
}

TEST(ProblemRobotFile, DrivesOverrideOnlyWhatTheyName) {
  // The Puma's DH table has motors: a drive entry changes the values it names and keeps the
  // others (gear ratio and rotor inertia of joint 2 stay the table's).
  const std::string text = "robot:\n  file: " + kRobotsDir + "puma560.yaml\n  drives:\n"
                           "    joint2: {viscous: 0.5, coulomb: 0.25}\n";
  const Problem p = parse_problem(text, "puma_problem.yaml");
  const JointDescription& j = p.robot.file->chain.joints[1];
  EXPECT_DOUBLE_EQ(j.friction.viscous, 0.5);
  EXPECT_DOUBLE_EQ(j.friction.coulomb, 0.25);
  EXPECT_TRUE(std::isnan(j.friction.coulomb_negative));  // a symmetric Coulomb replaces the pair
  EXPECT_DOUBLE_EQ(j.motor.gear_ratio, 107.815);         // robots.md, Puma link 2
  EXPECT_DOUBLE_EQ(j.motor.rotor_inertia, 200e-6);
  EXPECT_TRUE(j.motor.armature_only);                    // the table's `motors: armature`
}

TEST(ProblemRobotFile, DrivesTakeAnAsymmetricCoulombPairAndItsWidth) {
  // coulomb: [c_pos, c_neg] and coulomb_width (a sigmoid friction's 2/phi2): the chain's
  // friction at q̇ = ±w is F_v w ± ½(c+ + c−) tanh 1 + ½(c+ − c−) tanh² 1.
  const std::string text = "robot:\n  file: " + kRobotsDir + "puma560.yaml\n  drives:\n"
                           "    joint2: {viscous: 0.5, coulomb: [0.3, 0.7], coulomb_width: 0.2}\n";
  const Problem p = parse_problem(text, "puma_problem.yaml");
  const JointDescription& j = p.robot.file->chain.joints[1];
  EXPECT_DOUBLE_EQ(j.friction.coulomb, 0.3);
  EXPECT_DOUBLE_EQ(j.friction.coulomb_negative, 0.7);
  EXPECT_DOUBLE_EQ(j.friction.coulomb_width, 0.2);
  EXPECT_DOUBLE_EQ(p.robot.file->chain.joints[0].friction.coulomb_width, kCoulombWidth);  // not named: the default
  const SerialChain<double, Eigen::Dynamic> chain(p.robot.file->chain);
  const double t = std::tanh(1.0), sym = 0.5 * (0.3 + 0.7), asym = 0.5 * (0.3 - 0.7);
  Eigen::VectorXd qd = Eigen::VectorXd::Zero(6);
  for (double v : {0.2, -0.2}) {
    qd(1) = v;
    const double s = v > 0 ? t : -t;
    EXPECT_NEAR(chain.friction_torque<double>(qd)(1), 0.5 * v + sym * s + asym * s * s, 1e-12) << v;
  }
  // Bad values name the key and the limit.
  for (const auto& [entry, expect] :
       std::vector<std::pair<std::string, std::string>>{{"coulomb_width: 0", "robot.drives.joint2.coulomb_width = '0': must be > 0"},
                                                        {"coulomb_width: -0.1", "robot.drives.joint2.coulomb_width = '-0.1': must be > 0"},
                                                        {"coulomb: [0.3, -0.7]", "robot.drives.joint2.coulomb: c_neg = -0.7 (limit: >= 0"},
                                                        {"coulomb: [0.3, 0.7, 0.1]", "or the pair [c_pos, c_neg] (for qd > 0 and qd < 0), not a list of 3"}}) {
    const std::string bad = "robot:\n  file: " + kRobotsDir + "puma560.yaml\n  drives:\n    joint2: {" + entry + "}\n";
    try {
      parse_problem(bad, "bad.yaml");
      ADD_FAILURE() << entry << " was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.yaml:4"), std::string::npos) << e.what();
    }
  }
}

// problems/identification/panda_identification.yaml's drives against the sigmoid of Gaz et
// al. 2019, Table I (robots.md): phi1 / (1 + e^(-phi2 (qd + phi3))) - phi1 / (1 + e^(-phi2 phi3)).
// The chain's form has no shift phi3, so it is within 0.008 N m of it, not exact (0.0075 N m
// at most, joint 3); a swapped pair is off by |F_c+ - F_c-| (0.01-0.15 N m), a width off by
// 2x by 0.03 N m or more.
TEST(ProblemRobotFile, ThePandasPublishedFrictionIsTheSigmoidOfGazEtAl) {
  const double phi[7][3] = {{0.54615, 5.1181, 0.039533},  {0.87224, 9.0657, 0.025882}, {0.64068, 10.136, -0.04607},
                            {1.2794, 5.5903, 0.036194},   {0.83904, 8.3469, 0.026226}, {0.30301, 17.133, -0.021047},
                            {0.56489, 10.336, 0.0035526}};
  const Problem p = load_problem(std::string(ROBOTUNE_SOURCE_DIR) + "/problems/identification/panda_identification.yaml");
  const SerialChain<double, Eigen::Dynamic> chain(p.robot.file->chain);
  ASSERT_EQ(chain.dof(), 7);
  for (int j = 0; j < 7; ++j) {
    double worst = 0.0;
    for (int k = -400; k <= 400; ++k) {
      Eigen::VectorXd qd = Eigen::VectorXd::Zero(7);
      qd(j) = 0.005 * k;  // [rad/s], up to 2 rad/s
      const double* f = phi[j];
      const double sigmoid = f[0] / (1 + std::exp(-f[1] * (qd(j) + f[2]))) - f[0] / (1 + std::exp(-f[1] * f[2]));
      worst = std::max(worst, std::abs(chain.friction_torque<double>(qd)(j) - sigmoid));
    }
    EXPECT_LT(worst, 0.008) << "joint " << j + 1;
  }
}

TEST(ProblemRobotFile, ContentHashCoversTheRobotFile) {
  // A gains file records the problem's hash: a changed robot file is a changed problem.
  const std::string urdf = read_file(kRobotsDir + "scara_seed.urdf");
  const std::string a = ::testing::TempDir() + "hash_a.urdf", b = ::testing::TempDir() + "hash_b.urdf";
  std::ofstream(a) << urdf;
  std::ofstream(b) << replace_once(urdf, "<mass value=\"25\"/>", "<mass value=\"26\"/>");
  const Problem pa = parse_problem("robot:\n  file: " + a + "\n", "p.yaml");
  const Problem pb = parse_problem("robot:\n  file: " + b + "\n", "p.yaml");
  EXPECT_NE(pa.content_hash, pb.content_hash);
  EXPECT_DOUBLE_EQ(pb.robot.file->chain.joints[0].link.mass, 26.0);
}

TEST(ProblemRobotFile, ExtendsTheSeedAndReplacesItsRobotWhole) {
  // A problem that extends the seed and gives its robot as a file does not inherit the
  // seed's SCARA parameters (they would conflict with the file); it inherits the rest.
  const Problem p = parse_problem("extends: <seed>\nrobot:\n  file: " + kRobotsDir + "ur5.yaml\n", "p.yaml");
  ASSERT_TRUE(p.robot.file.has_value());
  EXPECT_EQ(p.robot.file->chain.joints.size(), 6u);
  EXPECT_DOUBLE_EQ(p.plant_payload, 5.0);                 // the seed's
  // the seed's, read as a chain's waypoints (position and the yaw phi as an orientation)
  EXPECT_EQ(p.chain.waypoints.size(), 5u);
  ASSERT_TRUE(p.chain.waypoints[0].rotation.has_value());
  EXPECT_TRUE(p.has_tuning_section);                      // the seed's
  // A problem in another folder that extends a file-robot problem: the robot path stays
  // relative to the file that wrote it.
  const std::string dir = ::testing::TempDir() + "robot_file_extends/";
  std::filesystem::create_directories(dir + "sub");
  std::filesystem::copy_file(kRobotsDir + "ur5.yaml", dir + "ur5.yaml",
                             std::filesystem::copy_options::overwrite_existing);
  std::ofstream(dir + "base.yaml") << "robot:\n  file: ur5.yaml\n";
  std::ofstream(dir + "sub/child.yaml") << "extends: ../base.yaml\nplant:\n  payload: 2\n";
  const Problem c = load_problem(dir + "sub/child.yaml");
  ASSERT_TRUE(c.robot.file.has_value());
  EXPECT_EQ(c.robot.file->path, dir + "ur5.yaml");
  EXPECT_EQ(c.robot.file->origin, dir + "base.yaml");
  EXPECT_DOUBLE_EQ(c.plant_payload, 2.0);
  // So does the controller's model file; one the extending file writes is relative to it.
  std::ofstream(dir + "model_base.yaml") << "robot:\n  file: ur5.yaml\ncontroller:\n  model: models/ur5_id.yaml\n";
  std::ofstream(dir + "sub/model_child.yaml") << "extends: ../model_base.yaml\n";
  EXPECT_EQ(load_problem(dir + "sub/model_child.yaml").controller.model, dir + "models/ur5_id.yaml");
  std::ofstream(dir + "sub/model_own.yaml") << "extends: ../model_base.yaml\ncontroller: {model: mine.yaml}\n";
  EXPECT_EQ(load_problem(dir + "sub/model_own.yaml").controller.model, dir + "sub/mine.yaml");
  EXPECT_EQ(load_problem(dir + "sub/model_child.yaml").robot.file->path, dir + "ur5.yaml");
}

TEST(ProblemRobotFile, EachBadEntryNamesFileLineKeyAndValue) {
  const std::string good = "    joint1: {gear_ratio: 1, rotor_inertia: 1.0e-4}\n";
  struct Case {
    std::string what, text, at, expect[2];
  };
  const std::vector<Case> cases{
      {"unknown joint", urdf_problem(good + "    joint9: {gear_ratio: 2}\n"), "joint9",
       {"robot.drives.joint9: no moving joint of", "(its joints: joint1, joint2, joint3, joint4)"}},
      {"negative inertia", urdf_problem("    joint2: {rotor_inertia: -1.0e-4}\n"), "rotor_inertia: -1",
       {"robot.drives.joint2.rotor_inertia = '-1.0e-4'", "must be >= 0"}},
      {"zero gear ratio", urdf_problem("    joint3: {gear_ratio: 0}\n"), "gear_ratio: 0",
       {"robot.drives.joint3.gear_ratio = '0'", "must be non-zero"}},
      {"misspelt key", urdf_problem("    joint1: {gear_ratio: 1, rotor_inertai: 0.1}\n"), "rotor_inertai",
       {"unknown key 'robot.drives.joint1.rotor_inertai'", "did you mean 'rotor_inertia'"}},
      {"not a number", urdf_problem("    joint4: {viscous: sticky}\n"), "sticky",
       {"robot.drives.joint4.viscous = 'sticky'", "expected a number"}},
      {"negative friction", urdf_problem("    joint4: {coulomb: -2}\n"), "coulomb: -2",
       {"robot.drives.joint4.coulomb = '-2'", "must be >= 0"}},
      {"not a boolean", urdf_problem("    joint1: {armature_only: perhaps}\n"), "perhaps",
       {"robot.drives.joint1.armature_only = 'perhaps'", "expected true or false"}},
      {"negative rotor mass", urdf_problem("    joint1: {rotor_mass: -3}\n"), "rotor_mass: -3",
       {"robot.drives.joint1.rotor_mass = '-3'", "must be >= 0"}},
      {"drives not a map", "robot:\n  file: " + kRobotsDir + "scara_seed.urdf\n  drives: [1, 2]\n", "drives:",
       {"robot.drives must be a mapping", ""}},
      {"misspelt robot key", "robot:\n  file: " + kRobotsDir + "scara_seed.urdf\n  drive: {}\n", "drive:",
       {"unknown key 'robot.drive'", "did you mean 'drives'"}},
      {"SCARA parameters with a file", "robot:\n  file: " + kRobotsDir + "scara_seed.urdf\n  parameters: {d0: 1}\n",
       "parameters:", {"robot.parameters", "not with robot.file"}},
      {"base link of a DH table", "robot:\n  file: " + kRobotsDir + "puma560.yaml\n  base: link1\n", "base:",
       {"robot.base = 'link1'", "selects a link of a URDF"}},
      {"missing robot file", "robot:\n  file: /nonexistent/arm.urdf\n", "file:",
       {"robot.file = '/nonexistent/arm.urdf'", "/nonexistent/arm.urdf"}},
      {"unknown tip link", "robot:\n  file: " + kRobotsDir + "ur5.urdf\n  tip: hand\n", "file:",
       {"no link named 'hand' (robot.tip)", "robot.file = '"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const std::string msg = parse_error(c.text);
    ASSERT_FALSE(msg.empty());
    EXPECT_NE(msg.find("bad.yaml:" + std::to_string(line_of(c.text, c.at)) + ":"), std::string::npos) << msg;
    for (const std::string& e : c.expect)
      if (!e.empty()) EXPECT_NE(msg.find(e), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace robotune
