// Problem files: the seed parses to the spec's numbers, and each class of bad input is an
// error that names the file, line, key and value.

#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "robotune/types.hpp"
#include "robotune/error.hpp"
#include "io/yaml_reader.hpp"
#include "robotune/problem/load_problem.hpp"
#include "support/text_edit.hpp"

namespace robotune {
namespace {

using testing::line_of;
using testing::replace_once;

std::string seed_text() { return std::string(seed_problem_text()); }

// The message of the robotune::Error that parsing `text` throws ("" if none).
std::string parse_error(const std::string& text) {
  try {
    parse_problem(text, "bad.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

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

}  // namespace
}  // namespace robotune
