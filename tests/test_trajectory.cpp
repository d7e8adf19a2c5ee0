// Trapezoidal timing law, via-point path and CLIK against closed forms, an independent
// implementation of spec §5 and brute-force searches.

#include <gtest/gtest.h>

#include "robotune/clik/clik.hpp"
#include "robotune/clik/problem_clik.hpp"
#include "robotune/error.hpp"
#include "robotune/model/scara_inverse_kinematics.hpp"
#include "robotune/problem/load_problem.hpp"
#include "robotune/problem/settings.hpp"
#include "robotune/trajectory/plan.hpp"
#include "robotune/trajectory/problem_path.hpp"
#include "support/spec_path.hpp"
#include "support/text_edit.hpp"

namespace robotune {
namespace {

TEST(TrapezoidalProfile, EndpointsAreaAndParameterizations) {
  const auto p = TrapezoidalProfile::from_acceleration_factor(0.7, 1.4, 1.25);
  // a = 4kL/T² = 5L/T² and s(T) = L: a few ULPs of O(1) values (observed exactly equal).
  EXPECT_NEAR(p.acceleration(), 5 * 0.7 / (1.4 * 1.4), 1e-15);
  EXPECT_EQ(p.evaluate(0).sd, 0.0);
  EXPECT_NEAR(p.evaluate(1.4).s, 0.7, 1e-15);
  // ṡ(T − δ) = a δ = 1.79e-12 at δ = 1e-12 (observed 1.786e-12). Tightened from 1e-9 to
  // 1e-11, which still fails if the deceleration ramp ends anywhere but at T.
  EXPECT_NEAR(p.evaluate(1.4 - 1e-12).sd, 0.0, 1e-11);
  // ∫ ṡ dt = L by Simpson's rule on each smooth piece.
  const double tc = p.blend_time();
  auto simpson = [&](double a, double b) {
    const int n = 1000;
    double sum = p.evaluate(a).sd + p.evaluate(b).sd;
    for (int i = 1; i < n; ++i) sum += (i % 2 ? 4 : 2) * p.evaluate(a + (b - a) * i / n).sd;
    return sum * (b - a) / (3 * n);
  };
  // Simpson is exact on the pieces (ṡ is piecewise linear): round-off of 3000 terms, observed
  // 5.3e-15.
  EXPECT_NEAR(simpson(0, tc) + simpson(tc, 1.4 - tc) + simpson(1.4 - tc, 1.4), 0.7, 1e-12);
  // The three parameterizations describe the same law: round-off of a different formula for
  // a and tc (observed max 1.1e-16).
  const auto v = TrapezoidalProfile::from_cruise_velocity(0.7, 1.4, p.cruise_velocity());
  const auto b = TrapezoidalProfile::from_blend_time(0.7, 1.4, tc);
  for (double tau = 0; tau <= 1.4; tau += 0.01) {
    EXPECT_NEAR(v.evaluate(tau).s, p.evaluate(tau).s, 1e-12);
    EXPECT_NEAR(b.evaluate(tau).s, p.evaluate(tau).s, 1e-12);
  }
  // k = 1 is the triangular profile: tc = T/2 (observed exactly 1).
  EXPECT_NEAR(TrapezoidalProfile::from_acceleration_factor(1, 2, 1).blend_time(), 1.0, 1e-15);
}

TEST(TrapezoidalProfile, InfeasibleRequestsNameTheBound) {
  auto message = [](auto f) {
    try { f(); } catch (const Error& e) { return std::string(e.what()); }
    return std::string();
  };
  EXPECT_NE(message([] { TrapezoidalProfile::from_acceleration_factor(1, 1, 0.9); }).find(">= 1"),
            std::string::npos);
  EXPECT_NE(message([] { TrapezoidalProfile::from_cruise_velocity(1, 1, 0.9); }).find("(L/T, 2L/T]"),
            std::string::npos);
  EXPECT_NE(message([] { TrapezoidalProfile::from_cruise_velocity(1, 1, 2.1); }).find("(L/T, 2L/T]"),
            std::string::npos);
  EXPECT_NE(message([] { TrapezoidalProfile::from_acceleration_factor(1, 0, 1.2); }).find("> 0"),
            std::string::npos);
  EXPECT_NE(message([] { TrapezoidalProfile::from_blend_time(1, 1, 0.6); }).find("(0, T/2]"),
            std::string::npos);
}

class SeedPathTest : public ::testing::Test {
 protected:
  Problem problem = seed_problem();
  ScaraModel<double> model = nominal_model(problem);
  ViaPointPath<4> path = operational_path(problem, model);
};

TEST_F(SeedPathTest, MatchesAnIndependentImplementationOfTheSpec) {
  testing::SpecPath spec;
  // Two implementations of the same closed forms: round-off only. Observed max 2.2e-16
  // (position), 5.6e-16 (velocity), 4.4e-16 (acceleration, |ẍ| ≤ 7.2 m/s²); the acceleration
  // bound is tightened from 1e-9 to the same 1e-12 as the others.
  for (int k = 0; k <= 4000; ++k) {
    const double t = k * 1e-3;
    Vec3 x, v, a;
    spec.eval(t, x, v, a);
    const PathSample<4> s = path.evaluate(t);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(s.position(i), x(i), 1e-12) << t;
      EXPECT_NEAR(s.velocity(i), v(i), 1e-12) << t;
      EXPECT_NEAR(s.acceleration(i), a(i), 1e-12) << t;
    }
    EXPECT_EQ(s.position(3), 0.0);
  }
}

TEST_F(SeedPathTest, ContinuousAtJoinsAndAccelerationBounded) {
  // At most two segments overlap (each starts after the one two back has ended), so |ẍ|
  // is bounded by the largest sum of two adjacent segments' accelerations a_j = 5 L_j/T_j².
  auto accel = [&](int j) {
    return 5.0 / std::pow(path.times()[j] - path.times()[j - 1], 2) *
           (path.points()[j] - path.points()[j - 1]).norm();
  };
  double bound = 0;
  for (int j = 1; j <= path.segment_count(); ++j)
    bound = std::max(bound, accel(j) + (j > 1 ? accel(j - 1) : 0.0));
  // Across a join at t ± δ, δ = 1e-9: |Δx| ≤ 2 δ |v| ≈ 2e-9 (|v| ≤ 1.2 m/s; observed 2.3e-9)
  // and |Δv| ≤ 2 δ |a| ≈ 1.7e-8 (observed 7.7e-9); a jump (a discontinuity) would be O(δ⁰).
  for (int j = 1; j <= path.segment_count(); ++j) {
    for (double tj : {path.segment_start(j), path.segment_end(j)}) {
      const auto a = path.evaluate(tj - 1e-9), b = path.evaluate(tj + 1e-9);
      EXPECT_LT((a.position - b.position).norm(), 1e-8);
      EXPECT_LT((a.velocity - b.velocity).norm(), 1e-7);
    }
  }
  // The bound is derived above (8.66 m/s² on the seed); observed peak 7.15 m/s².
  for (double t = 0; t <= 4; t += 1e-3) EXPECT_LE(path.evaluate(t).acceleration.norm(), bound);
}

TEST_F(SeedPathTest, IntegralOfSpeedIsTheSegmentLength) {
  for (int j = 1; j <= path.segment_count(); ++j) {
    const double t0 = path.segment_start(j), t1 = path.segment_end(j);
    const int n = 20000;
    double sum = 0;  // trapezoidal rule; ṡ is piecewise linear, the error is O(h²)
    for (int i = 0; i < n; ++i) {
      const double a = t0 + (t1 - t0) * i / n, b = t0 + (t1 - t0) * (i + 1) / n;
      sum += 0.5 * (path.segment_progress(j, a).sd + path.segment_progress(j, b).sd) * (b - a);
    }
    // The trapezoidal rule is exact on linear pieces; its error comes from the two cells
    // that straddle the kinks of ṡ, ≤ 2·a h²/8 with h = T/20000 ≈ 5e-5 s, a ≤ 5 m/s²:
    // ~3e-9, plus round-off of 20000 terms. Observed max 9.9e-10.
    EXPECT_NEAR(sum, path.segment_length(j), 1e-7);
    // s(t1) = L by construction: a few ULPs (observed exactly equal).
    EXPECT_NEAR(path.segment_progress(j, t1).s, path.segment_length(j), 1e-15);
  }
}

// Four segments of the seed end at t = 4.0 s and every join is anticipated by 0.2 s:
// 4.0 − 3·0.2 = 3.4 s. The position there is the last waypoint to a few ULPs (observed
// exactly); 10 ms before arrival, still 3.5e-4 m away (½ a t², bound 1e-5).
TEST_F(SeedPathTest, ArrivesAtThreePointFourSeconds) {
  EXPECT_NEAR(path.arrival_time(), 3.4, 1e-15);
  EXPECT_LT((path.evaluate(3.4).position - path.points().back()).norm(), 1e-15);
  EXPECT_GT((path.evaluate(3.39).position - path.points().back()).norm(), 1e-5);
  EXPECT_EQ(path.evaluate(3.9).velocity.norm(), 0.0);
}

TEST_F(SeedPathTest, ClosestApproachAgainstABruteForceSearch) {
  const PlanReport plan = plan_problem(problem);
  ASSERT_EQ(plan.closest.size(), 5u);
  for (std::size_t j = 0; j < 5; ++j) {
    double best = 1e9;
    for (int k = 0; k <= 400000; ++k)
      best = std::min(best, (path.evaluate(k * 1e-5).position - path.points()[j]).head<3>().norm());
    // The scan's step is 1e-5 s at ≤ 1.2 m/s; near an interior minimum d(t) is quadratic,
    // so the sampled minimum is within ~v²Δt²/(8 d) ≈ 1e-9 m for the 18 mm pass (the first
    // and last waypoints are hit at sampled times). Observed max 1.8e-10.
    EXPECT_NEAR(plan.closest[j].distance, best, 1e-8) << j;
  }
  EXPECT_EQ(plan.closest.front().distance, 0.0);
  EXPECT_GT(plan.closest[1].distance, 1e-3);  // passes near, not through (observed 17.7 mm)
}

std::string path_error(const std::string& text) {
  try {
    const Problem p = parse_problem(text, "bad.yaml");
    operational_path(p, nominal_model(p));
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(TrajectoryErrors, NamesTheWaypointAndLine) {
  const std::string seed(seed_problem_text());
  const std::string t1 = testing::replace_once(seed, "t: 2.0}", "t: 0.5}");
  std::string msg = path_error(t1);
  EXPECT_NE(msg.find("bad.yaml:" + std::to_string(testing::line_of(t1, "t: 0.5}")) +
                     ": trajectory.waypoints[2]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("times must increase"), std::string::npos) << msg;

  msg = path_error(testing::replace_once(seed, "anticipation: 0.2 ", "anticipation: 0.7 "));
  EXPECT_NE(msg.find("trajectory.waypoints[1]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("anticipation"), std::string::npos) << msg;

  // Δt_3 = 0.5 + 1.0: segment 3 starts at 2.0 − 1.5 = 0.5 s, before segment 1 ends (0.6 s).
  msg = path_error(testing::replace_once(seed, "anticipation: 0.2 ", "anticipation: [0.5, 1.0, 0.2] "));
  EXPECT_NE(msg.find("before segment 1 has ended"), std::string::npos) << msg;

  const std::string t3 = testing::replace_once(seed, "{p: [0.5, -0.6, 0.5]", "{p: [1.5, -0.6, 0.5]");
  msg = path_error(t3);
  EXPECT_NE(msg.find(":" + std::to_string(testing::line_of(t3, "[1.5, -0.6")) +
                     ": trajectory.waypoints[2]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unreachable"), std::string::npos) << msg;
}

// Joint space: the same timing law per joint; point to point, each joint starts with its
// own a_i = 4 k L_i / T² and arrives at T; via points join continuously.
TEST(JointPath, PointToPointAndViaPointsFollowTheTimingLawPerJoint) {
  const Vec4 a(0.1, -1.2, 0.4, 0.0), b(0.6, -0.4, 0.7, 2.0), c(0.2, -0.8, 0.5, -1.0);
  const ViaPointPath<4> p2p({a, b}, {0.0, 2.0}, {}, 1.25);
  for (int i = 0; i < 4; ++i) {
    const double L = std::abs(b(i) - a(i)), sign = b(i) > a(i) ? 1 : -1;
    // Constant in the blend: round-off of O(1) values (observed exactly equal).
    EXPECT_NEAR(p2p.evaluate(1e-6).acceleration(i), sign * 4 * 1.25 * L / 4.0, 1e-12);
  }
  EXPECT_LT((p2p.evaluate(2.0).position - b).norm(), 1e-15);  // observed exactly 0
  // Arrival 3.5 − 0.3 = 3.2 s; the joins as in the operational path: |Δx| ≤ 2 δ |q̇|,
  // |Δq̇| ≤ 2 δ |q̈| at δ = 1e-9 (observed 4.1e-9 and 1.6e-8).
  const ViaPointPath<4> via({a, b, c}, {0.0, 2.0, 3.5}, {0.3}, 1.25);
  EXPECT_NEAR(via.arrival_time(), 3.2, 1e-15);
  for (double t : {via.segment_start(2), via.segment_end(1)}) {
    EXPECT_LT((via.evaluate(t - 1e-9).position - via.evaluate(t + 1e-9).position).norm(), 1e-8);
    EXPECT_LT((via.evaluate(t - 1e-9).velocity - via.evaluate(t + 1e-9).velocity).norm(), 1e-7);
  }
  // Through a problem file: a joint-space trajectory section plans and simulates.
  Problem problem = seed_problem();
  problem.trajectory.space = PathSpace::kJoint;
  problem.trajectory.joint_waypoints = {a, b, c};
  problem.trajectory.joint_times = {0.0, 2.0, 3.5};
  EXPECT_EQ(plan_problem(problem).samples.size(), 4001u);
  problem.trajectory.joint_waypoints[1](2) = 1.2;  // d3 above its limit
  EXPECT_THROW(plan_problem(problem), Error);
}

TEST(Clik, SecondOrderFollowsTheSeedPath) {
  const Problem problem = seed_problem();
  const ClikResult<4> r = run_problem_clik(problem, clik_settings(problem.clik));
  EXPECT_TRUE(r.finite);
  // RK4's global error is O(h⁴): observed 2.1e-10 at h = 1 ms and 1/16 of it at h/2 (below);
  // remeasured 2.14e-10 and ratio 16.35.
  // 1e-8 leaves a factor 50 and is 10⁵ tighter than the 1e-3 m this test used to accept.
  EXPECT_LT(r.max_abs_error.maxCoeff(), 1e-8);
  {
    ClikSettings<4> fine = clik_settings(problem.clik);
    fine.step /= 2;
    const double ratio = r.max_abs_error.maxCoeff() /
                         run_problem_clik(problem, fine).max_abs_error.maxCoeff();
    EXPECT_GT(ratio, 12.0);  // fourth order: 16 (observed 16.35)
    EXPECT_LT(ratio, 20.0);
  }
  EXPECT_FALSE(r.limits_violated) << r.brief_report();
  EXPECT_EQ(r.samples.size(), 4001u);
  // The CLIK's own kinematics agree with the closed-form IK of the path. The CLIK's task
  // error is ≤ 2.1e-10 m, so q differs by about |J_A⁻¹|·2e-10 (observed 2.3e-10 rad) and q̇
  // by the CLIK's correction K_D ė + K_P e (observed 2.2e-8 rad/s). Tightened from 1e-6 /
  // 1e-5 to 1e-8 / 1e-6, a factor ~45 above what is observed.
  const ScaraModel<double> model = nominal_model(problem);
  const ViaPointPath<4> path = operational_path(problem, model);
  for (std::size_t k = 0; k < r.samples.size(); k += 97) {
    const auto ik = ik_setpoint(model, path, r.samples[k].t, r.samples[k].q);
    EXPECT_LT((ik.q - r.samples[k].q).norm(), 1e-8);
    EXPECT_LT((ik.qd - r.samples[k].qd).norm(), 1e-6);
  }
}

// A perturbed start: the error dynamics are linear, ë + K_D ė + K_P e = 0 (second order)
// and ė + K e = 0 (first order, inverse), so e(t) follows the closed forms.
TEST(Clik, PerturbedStartConvergesAtTheRateOfItsGains) {
  const Problem problem = seed_problem();
  const ScaraModel<double> model = nominal_model(problem);
  const ViaPointPath<4> path = operational_path(problem, model);
  const Vec4 q0 = clik_start(problem) + Vec4(0.01, -0.02, 0.005, 0.01);
  const Vec4 e0 = path.evaluate(0).position - model.forward_kinematics(q0);
  ClikSettings<4> s2 = clik_settings(problem.clik);
  const ClikResult<4> r2 = run_clik(model, path, s2, q0, 0.2, 1e-3);
  const double w = 50.0;  // K_P = 2500 = ω², K_D = 100 = 2ω: critically damped
  // RK4 at h = 1 ms with ωh = 0.05: relative error ~(ωh)⁴/120 per unit ωt ≈ 5e-8; the
  // tracking of the path itself adds ~2e-10 m. Observed max 3.9e-10 m = 5 % of 1e-6·|e0|
  // (first order at h = 1e-4: 1.5e-10 m, 2 %).
  for (int k : {10, 30, 60, 100}) {
    const double t = r2.samples[k].t;
    const Vec4 expected = e0 * (1 + w * t) * std::exp(-w * t);
    EXPECT_LT((r2.samples[k].e - expected).norm(), 1e-6 * e0.norm()) << t;
  }
  ClikSettings<4> s1 = s2;
  s1.order = 1;
  s1.step = 1e-4;  // h K = 0.05: RK4's own error stays far below the tolerance
  const ClikResult<4> r1 = run_clik(model, path, s1, q0, 0.2, 1e-3);
  for (int k : {2, 5, 10}) {
    const double t = r1.samples[k].t;
    EXPECT_LT((r1.samples[k].e - e0 * std::exp(-500 * t)).norm(), 1e-6 * e0.norm()) << t;
  }
}

// Near the elbow singularity (s2 → 0 as the arm stretches) the damped least-squares
// inverse takes over and keeps the joint velocities bounded. The target lies 1e-7 m inside
// the workspace boundary (|sin θ2| ≈ 9e-4 there): the exact inverse amplifies the CLIK's
// correction by 1/|sin θ2| and the undamped run blows up (observed peak |q̇| 3e125 rad/s,
// stopping after 1008 of 1501 samples), while the path itself needs about 2 rad/s: with
// r = cos(θ2/2) and a trapezoidal arrival ṙ = √(2 a d), d ≈ θ2²/8, θ̇2 tends to 2√a, and
// a = 4 k L / T² = 1 m/s² here (the review's Appendix B finds 2.004 rad/s at 0.9995 m).
TEST(Clik, DampedLeastSquaresNearTheStretchedArm) {
  const Problem problem = seed_problem();
  const ScaraModel<double> model = nominal_model(problem);
  const Vec4 a(0.0, -0.8, 0.5, 0.0), b(0.0, -0.9999999, 0.5, 0.0);  // 1e-7 m inside reach
  const ViaPointPath<4> path({a, b}, {0.0, 1.0}, {}, 1.25);
  const Vec4 q0 = inverse_kinematics(model, a).solutions[0];
  const std::size_t expected_samples = 1501;  // 1.5 s at 1 ms
  auto peak_speed = [](const ClikResult<4>& r) {
    double peak = 0;
    for (const auto& sample : r.samples) peak = std::max(peak, sample.qd.cwiseAbs().maxCoeff());
    return peak;
  };
  const double bound = 5.0;  // rad/s: 2.5 times what the path needs
  ClikSettings<4> s = clik_settings(problem.clik);
  s.singularity_threshold = 0.0;  // exact inverse everywhere
  const ClikResult<4> undamped = run_clik(model, path, s, q0, 1.5, 1e-3);
  EXPECT_EQ(undamped.damped_steps, 0);
  EXPECT_TRUE(!undamped.finite || undamped.samples.size() < expected_samples ||
              peak_speed(undamped) > bound)
      << "the undamped CLIK should not survive this target";

  s.singularity_threshold = 0.1;
  const ClikResult<4> damped = run_clik(model, path, s, q0, 1.5, 1e-3);
  EXPECT_TRUE(damped.finite);
  EXPECT_EQ(damped.samples.size(), expected_samples);
  EXPECT_GT(damped.damped_steps, 0);
  EXPECT_LT(peak_speed(damped), bound);  // observed 2.02 rad/s
  // The target sits where |sin θ2| ≈ 9e-4: the run reaches the singular zone, below the
  // 0.1 damping threshold (observed 0.0127).
  EXPECT_LT(std::abs(std::sin(damped.samples.back().q(1))), 0.1);
  // Damping trades accuracy for boundedness: observed final error 2.0e-5 m; 1e-4 m is a
  // factor 5, and far below the 0.1 m an undamped blow-up or a stall would leave.
  EXPECT_LT(damped.samples.back().e.head<2>().norm(), 1e-4);
}

TEST(Clik, TransposeMethodConvergesOnAReachableTarget) {
  const Problem problem = seed_problem();
  const ScaraModel<double> model = nominal_model(problem);
  const Vec4 target(0.6, -0.3, 0.4, 0.3);
  const ViaPointPath<4> still({target, target}, {0.0, 1.0}, {}, 1.25);
  ClikSettings<4> s = clik_settings(problem.clik);
  s.order = 1;
  s.method = ClikSettings<4>::Method::kTranspose;
  const Vec4 q0 = inverse_kinematics(model, Vec4(0.5, -0.5, 0.6, 0.0)).solutions[0];
  const ClikResult<4> r = run_clik(model, still, s, q0, 2.0, 1e-3);
  // Starts 0.42 m away (observed); the transpose law converges exponentially, to round-off
  // after 2 s (observed 8.2e-16 m). Tightened from 1e-6 to 1e-12: a law that stalls or
  // converges only linearly fails it.
  EXPECT_GT(r.samples.front().e.norm(), 0.1);
  EXPECT_LT(r.samples.back().e.norm(), 1e-12);
}

}  // namespace
}  // namespace robotune
