// Generated tuning scenario sets (issue 13 item 6): the grid's values and order, the random
// draws' documented formula, ranges and statistics, the count limit, and the problem file's
// tuning.scenario_set with its errors.

#include <cmath>
#include <random>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "robotune/error.hpp"
#include "robotune/problem/load_problem.hpp"
#include "support/problem_error.hpp"
#include "robotune/problem/scenario_set.hpp"

namespace robotune {
namespace {

const std::string kRobotsDir = ROBOTUNE_SOURCE_DIR "/robots/";

std::string parse_error(const std::string& text) { return testing::problem_parse_error(text, "set.yaml"); }

TEST(ScenarioSet, GridHasEveryCombinationInTheDocumentedOrder) {
  ScenarioSetSpec s;
  s.payload = {0.0, 6.0};
  s.mass_scale = {0.9, 1.1};
  s.points = 3;
  s.noise_seeds = 2;
  const std::vector<Scenario> v = generate_scenarios(s);
  ASSERT_EQ(v.size(), 18u);  // 3 payloads × 3 mass scales × 2 seeds
  EXPECT_EQ(scenario_count(s), 18u);
  const double payloads[3] = {0.0, 3.0, 6.0}, scales[3] = {0.9, 1.0, 1.1};
  std::size_t k = 0;
  for (double p : payloads)
    for (double m : scales)
      for (unsigned seed = 1; seed <= 2; ++seed, ++k) {
        SCOPED_TRACE(k);
        EXPECT_NEAR(v[k].payload, p, 1e-15);
        EXPECT_NEAR(v[k].mass_scale, m, 1e-15);
        EXPECT_EQ(v[k].noise_seed, seed);
        EXPECT_FALSE(v[k].payload_com.has_value());
      }
  // The ends are exact, not accumulated.
  EXPECT_EQ(v.back().payload, 6.0);
  EXPECT_EQ(v.back().mass_scale, 1.1);
  // A fixed quantity adds no axis to the grid.
  s.mass_scale = {1.0, 1.0};
  s.noise_seeds = 0;
  EXPECT_EQ(generate_scenarios(s).size(), 3u);
}

TEST(ScenarioSet, GridOverTheCentreOfMass) {
  ScenarioSetSpec s;
  s.payload = {3.0, 3.0};
  s.payload_com = std::array<ScenarioRange, 3>{ScenarioRange{-0.02, 0.02}, ScenarioRange{0.0, 0.0},
                                               ScenarioRange{0.03, 0.09}};
  s.points = 4;
  const std::vector<Scenario> v = generate_scenarios(s);
  ASSERT_EQ(v.size(), 16u);  // x and z ranged, 4 points each
  std::set<std::pair<double, double>> xz;
  for (const Scenario& sc : v) {
    ASSERT_TRUE(sc.payload_com.has_value());
    EXPECT_EQ((*sc.payload_com)(1), 0.0);
    EXPECT_EQ(sc.payload, 3.0);
    xz.insert({(*sc.payload_com)(0), (*sc.payload_com)(2)});
  }
  EXPECT_EQ(xz.size(), 16u);
  // z varies fastest: the first two scenarios share x and step z by (0.09 − 0.03)/3.
  EXPECT_NEAR((*v[1].payload_com)(2) - (*v[0].payload_com)(2), 0.02, 1e-15);
  EXPECT_EQ((*v[1].payload_com)(0), (*v[0].payload_com)(0));
}

TEST(ScenarioSet, RandomDrawsFollowTheDocumentedFormulaAndFillTheRanges) {
  ScenarioSetSpec s;
  s.sampling = ScenarioSampling::kRandom;
  s.payload = {0.0, 6.0};
  s.mass_scale = {0.8, 1.2};
  s.samples = 256;
  s.seed = 11;
  const std::vector<Scenario> v = generate_scenarios(s);
  ASSERT_EQ(v.size(), 256u);
  // The header's formula, written out: payload then mass scale from one mt19937_64 stream.
  std::mt19937_64 g(11);
  for (std::size_t i = 0; i < 3; ++i) {
    const double u1 = static_cast<double>(g() >> 11) / 9007199254740992.0;  // 2^53
    const double u2 = static_cast<double>(g() >> 11) / 9007199254740992.0;
    EXPECT_EQ(v[i].payload, 0.0 + (6.0 - 0.0) * u1) << i;
    EXPECT_EQ(v[i].mass_scale, 0.8 + (1.2 - 0.8) * u2) << i;
  }
  double mean = 0.0, lo = 1e9, hi = -1e9;
  std::set<unsigned> seeds;
  for (const Scenario& sc : v) {
    EXPECT_GE(sc.payload, 0.0);
    EXPECT_LT(sc.payload, 6.0);
    EXPECT_GE(sc.mass_scale, 0.8);
    EXPECT_LT(sc.mass_scale, 1.2);
    mean += sc.payload / 256.0;
    lo = std::min(lo, sc.payload);
    hi = std::max(hi, sc.payload);
    seeds.insert(sc.noise_seed);
  }
  // Uniform on [0, 6]: the mean of 256 draws has a standard deviation of
  // 6/√12/√256 = 0.108; 4 of them is a 6e-5 chance of a false failure for any seed.
  EXPECT_NEAR(mean, 3.0, 4 * 0.108);
  EXPECT_LT(lo, 0.2);  // P(no draw below 0.2) = (1 − 0.2/6)^256 = 2e-4
  EXPECT_GT(hi, 5.8);
  EXPECT_EQ(seeds.size(), 256u);  // every sample its own noise seed, 1..256
  EXPECT_EQ(*seeds.begin(), 1u);
  EXPECT_EQ(*seeds.rbegin(), 256u);
  // Reproducible for a seed; another seed draws other numbers; noise seeds may cycle.
  EXPECT_EQ(generate_scenarios(s)[100].payload, v[100].payload);
  s.seed = 12;
  EXPECT_NE(generate_scenarios(s)[0].payload, v[0].payload);
  s.noise_seeds = 4;
  const std::vector<Scenario> cycled = generate_scenarios(s);
  EXPECT_EQ(cycled[4].noise_seed, 1u);
  EXPECT_EQ(cycled[7].noise_seed, 4u);
}

TEST(ScenarioSet, TooManyScenariosAreRefusedBeforeAnyIsMade) {
  ScenarioSetSpec s;
  s.payload = {0.0, 1.0};
  s.mass_scale = {0.5, 1.5};
  s.payload_com = std::array<ScenarioRange, 3>{ScenarioRange{0, 1}, ScenarioRange{0, 1}, ScenarioRange{0, 1}};
  s.points = 1000;  // 1000^5 = 1e15 scenarios
  EXPECT_GT(scenario_count(s), kMaxScenarios);
  try {
    generate_scenarios(s);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("above the limit of 4096"), std::string::npos) << e.what();
  }
}

TEST(ScenarioSet, ProblemFileExpandsIntoTheScenarioList) {
  const Problem p = parse_problem(
      "extends: <seed>\n"
      "tuning:\n"
      "  scenario_set: {payload: [2, 8], mass_scale: [0.9, 1.1], points: 2, noise_seeds: 3}\n",
      "set.yaml");
  ASSERT_EQ(p.tuning.scenarios.size(), 12u);
  EXPECT_EQ(p.tuning.scenarios[0].payload, 2.0);
  EXPECT_EQ(p.tuning.scenarios[11].payload, 8.0);
  EXPECT_EQ(p.tuning.scenarios[11].mass_scale, 1.1);
  EXPECT_EQ(p.tuning.scenarios[11].noise_seed, 3u);
  const Problem r = parse_problem(
      "extends: <seed>\n"
      "tuning:\n"
      "  scenario_set: {sampling: random, samples: 64, seed: 5, payload: [0, 10]}\n",
      "set.yaml");
  ASSERT_EQ(r.tuning.scenarios.size(), 64u);
  for (const Scenario& sc : r.tuning.scenarios) EXPECT_EQ(sc.mass_scale, 1.0);
  // On a robot file the centre of mass may vary; an axis not written keeps plant.payload_com.
  const Problem c = parse_problem("robot:\n  file: " + kRobotsDir +
                                      "ur5.yaml\n"
                                      "plant: {payload: 3, payload_com: [0, 0, 0.05]}\n"
                                      "tuning:\n"
                                      "  scenario_set: {payload: 3, payload_com: {x: [-0.02, 0.02]}, points: 3}\n",
                                  "set.yaml");
  ASSERT_EQ(c.tuning.scenarios.size(), 3u);
  ASSERT_TRUE(c.tuning.scenarios[2].payload_com.has_value());
  EXPECT_EQ((*c.tuning.scenarios[2].payload_com)(0), 0.02);
  EXPECT_EQ((*c.tuning.scenarios[2].payload_com)(2), 0.05);
}

TEST(ScenarioSet, BadSetsNameTheKeyAndTheLimit) {
  struct Case {
    std::string what, set, expect[2];
  };
  const std::vector<Case> cases{
      {"both forms", "  scenarios: [{payload: 1}]\n  scenario_set: {payload: [0, 1]}\n",
       {"tuning.scenario_set", "not both"}},
      {"reversed range", "  scenario_set: {payload: [5, 1]}\n", {"tuning.scenario_set.payload", "lower end is above"}},
      {"negative payload", "  scenario_set: {payload: [-1, 1]}\n", {"tuning.scenario_set.payload", ">= 0"}},
      {"grid with samples", "  scenario_set: {payload: [0, 1], samples: 9}\n",
       {"tuning.scenario_set.samples", "grid takes points"}},
      {"random without samples", "  scenario_set: {sampling: random, payload: [0, 1]}\n",
       {"tuning.scenario_set.samples", "missing value"}},
      {"misspelt sampling", "  scenario_set: {sampling: randon, payload: [0, 1]}\n",
       {"tuning.scenario_set.sampling", "random"}},
      {"too many", "  scenario_set: {payload: [0, 1], mass_scale: [0.5, 1.5], points: 70}\n",
       {"tuning.scenario_set.points", "4900 scenarios, above the limit of 4096"}},
      {"too many random", "  scenario_set: {sampling: random, samples: 5000, payload: [0, 1]}\n",
       {"tuning.scenario_set.samples", "above the limit of 4096"}},
      {"centre of mass on the SCARA", "  scenario_set: {payload_com: {x: [0, 0.1]}}\n",
       {"tuning.scenario_set.payload_com", "point mass on the quill"}},
      {"hand-written centre of mass on the SCARA", "  scenarios: [{payload: 1, payload_com: [0, 0, 0.1]}]\n",
       {"payload_com", "point mass on the quill"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const std::string e = parse_error("extends: <seed>\ntuning:\n" + c.set);
    for (const std::string& part : c.expect) EXPECT_NE(e.find(part), std::string::npos) << e;
    EXPECT_NE(e.find("set.yaml:"), std::string::npos) << e;
  }
}

}  // namespace
}  // namespace robotune
