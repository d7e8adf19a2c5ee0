// Orientation along a via-point path (../shared/spec/orientation-path.md) and the quaternion
// orientation error (Siciliano §3.7.3), checked against finite differences of R_d, the
// single-segment closed form, and the exact identity e_O = sin(δ/2) â.

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "robotune/trajectory/orientation_path.hpp"
#include "robotune/trajectory/rotation.hpp"

namespace robotune {
namespace {

Eigen::Vector3d vee(const Eigen::Matrix3d& S) { return {S(2, 1), S(0, 2), S(1, 0)}; }

Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

// Four waypoints with large turns (one of π, one of zero) and anticipation, so that two
// segments overlap in both transitions.
struct Fixture {
  ViaPointPath<3> timing;
  std::vector<Eigen::Matrix3d> R;
  OrientationPath path;
  Fixture(double anticipation) {
    std::mt19937 rng(7);
    R = {random_rotation(rng)};
    R.push_back(R[0] * rotation_exp<double>(Eigen::Vector3d(0.3, -1.1, 0.8)));
    R.push_back(R[1] * rotation_exp<double>(kPi * Eigen::Vector3d(0.0, 0.6, 0.8)));  // θ = π
    R.push_back(R[2]);                                                                   // θ = 0
    R.push_back(R[3] * rotation_exp<double>(Eigen::Vector3d(-0.4, 0.2, 0.1)));
    std::vector<Vector<double, 3>> p(5, Vector<double, 3>::Zero());
    for (int j = 1; j < 5; ++j) p[j] = p[j - 1] + Vector<double, 3>(0.1 * j, 0.0, 0.05);
    timing = ViaPointPath<3>(p, {0.0, 1.0, 2.5, 3.5, 5.0}, {anticipation}, 1.5);
    path = OrientationPath(R, timing);
  }
};

TEST(OrientationPath, StartsAndEndsAtTheWaypointsAndPassesThemWithoutAnticipation) {
  const Fixture f(0.0);
  EXPECT_LT((f.path.evaluate(-1.0).rotation - f.R.front()).norm(), 1e-12);
  EXPECT_LT((f.path.evaluate(9.0).rotation - f.R.back()).norm(), 1e-12);
  const std::vector<double> t = f.timing.times();
  for (int j = 0; j < 5; ++j) {
    const OrientationSample s = f.path.evaluate(t[j]);
    EXPECT_LT((s.rotation - f.R[j]).norm(), 1e-12) << "waypoint " << j;
    EXPECT_LT(s.angular_velocity.norm(), 1e-12) << "at rest at waypoint " << j;
  }
  EXPECT_NEAR(f.path.segment_angle(2), kPi, 1e-9);
  EXPECT_EQ(f.path.segment_angle(3), 0.0);
}

TEST(OrientationPath, OneSegmentIsTheRotationAboutItsAxisWithTheTimingLaw) {
  // Inside segment 1 alone: R_d = R_0 Exp(σ θ r̂), ω = θ σ̇ R_0 r̂, ω̇ = θ σ̈ R_0 r̂.
  const Fixture f(0.3);
  const double theta = f.path.segment_angle(1);
  const Eigen::Vector3d r = f.path.segment_axis(1);
  for (double t : {0.1, 0.4, 0.65}) {
    const ProfileSample p = f.timing.segment_profile(1).evaluate(t - f.timing.segment_start(1));
    const OrientationSample s = f.path.evaluate(t);
    EXPECT_LT((s.rotation - f.R[0] * rotation_exp<double>(p.s * theta * r)).norm(), 1e-12);
    EXPECT_LT((s.angular_velocity - theta * p.sd * f.R[0] * r).norm(), 1e-12);
    EXPECT_LT((s.angular_acceleration - theta * p.sdd * f.R[0] * r).norm(), 1e-12);
  }
}

TEST(OrientationPath, AngularVelocityAndAccelerationAreTheDerivativesOfTheOrientation) {
  // ω = vee(Ṙ_d R_dᵀ), and ω̇ against central differences of the analytic ω, h = 1e-5 s:
  // truncation O(h² · third derivative) ≈ 1e-10 · 10² and rounding ≈ 1e-16 / h = 1e-11, so
  // 1e-6 holds with a wide margin, while a wrong sign or a missing ω_{<j} × a_j term
  // (≈ 1 rad/s² in the overlaps) fails it.
  const Fixture f(0.4);
  const double h = 1e-5;
  int in_overlap = 0;
  for (double t = 0.013; t < 5.0; t += 0.0371) {
    // Skip points within h of a breakpoint, where σ̈ jumps and a difference straddles it.
    bool near_break = false;
    for (double b : f.timing.breakpoints()) near_break |= std::abs(t - b) < 2 * h;
    if (near_break) continue;
    int moving = 0;
    for (int j = 1; j <= f.timing.segment_count(); ++j)
      moving += t > f.timing.segment_start(j) && t < f.timing.segment_end(j);
    in_overlap += moving == 2;
    const OrientationSample s = f.path.evaluate(t), a = f.path.evaluate(t + h), b = f.path.evaluate(t - h);
    const Eigen::Matrix3d Rdot = (a.rotation - b.rotation) / (2 * h);
    EXPECT_LT((vee(Rdot * s.rotation.transpose()) - s.angular_velocity).norm(), 1e-6) << "t = " << t;
    const Eigen::Vector3d wdot = (a.angular_velocity - b.angular_velocity) / (2 * h);
    EXPECT_LT((wdot - s.angular_acceleration).norm(), 1e-6) << "t = " << t;
    EXPECT_LT((s.rotation.transpose() * s.rotation - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  }
  EXPECT_GT(in_overlap, 5);  // the overlaps, where the composition matters, were visited
}

TEST(OrientationPath, BadOrientationsNameTheWaypoint) {
  const Fixture f(0.0);
  std::vector<Eigen::Matrix3d> R = f.R;
  R[2](0, 0) += 1e-3;
  try {
    OrientationPath(R, f.timing);
    FAIL() << "a matrix 1e-3 from a rotation was accepted";
  } catch (const PathError& e) {
    EXPECT_EQ(e.waypoint(), 2);
    EXPECT_NE(std::string(e.what()).find("limit is 1e-6"), std::string::npos) << e.what();
  }
  R = f.R;
  R[1] = -R[1];  // a reflection: det = −1
  EXPECT_THROW(OrientationPath(R, f.timing), PathError);
  R = f.R;
  R.pop_back();
  EXPECT_THROW(OrientationPath(R, f.timing), PathError);
}

TEST(Rotation, ExpAndLogAreInverseUpToPi) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    Eigen::Vector3d axis(u(rng), u(rng), u(rng));
    axis.normalize();
    const double theta = (k == 0 ? 0.0 : k == 1 ? kPi - 1e-9 : k == 2 ? 1e-10 : kPi * (0.5 + 0.5 * u(rng)));
    const Eigen::Matrix3d R = rotation_exp<double>(theta * axis);
    // Against Eigen's angle-axis (an independent Rodrigues).
    EXPECT_LT((R - Eigen::AngleAxisd(theta, axis).toRotationMatrix()).norm(), 1e-14);
    EXPECT_LT((rotation_exp<double>(rotation_log(R)) - R).norm(), 1e-12);
    EXPECT_LE(rotation_log(R).norm(), kPi + 1e-12);
  }
}

TEST(Rotation, RollPitchYawIsRzRyRxAndQuaternionsAreScalarFirst) {
  const Eigen::Matrix3d R = rotation_from_rpy(0.3, -0.2, 1.1);
  const auto Rx = [](double a) { return Eigen::Matrix3d(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX())); };
  const auto Ry = [](double a) { return Eigen::Matrix3d(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY())); };
  const auto Rz = [](double a) { return Eigen::Matrix3d(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ())); };
  EXPECT_LT((R - Rz(1.1) * Ry(-0.2) * Rx(0.3)).norm(), 1e-15);
  // [w, x, y, z] = [cos(θ/2), sin(θ/2) â]: a quarter turn about z.
  const double c = std::cos(kPi / 4), s = std::sin(kPi / 4);
  EXPECT_LT((rotation_from_quaternion(c, 0, 0, s) - Rz(kPi / 2)).norm(), 1e-15);
  EXPECT_TRUE(quaternion_problem(c, 0, 0, s).empty());
  EXPECT_NE(quaternion_problem(1, 0, 0, 0.01).find("norm"), std::string::npos);
  EXPECT_FALSE(quaternion_problem(NAN, 0, 0, 1).empty());
}

TEST(OrientationError, IsTheVectorPartOfTheRelativeQuaternion) {
  // R_d = Exp(δ â) R ⇒ e_O = sin(δ/2) â exactly (for δ ∈ [0, π), η of both ≥ 0 chosen
  // consistently); zero for equal orientations.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 100; ++k) {
    const Eigen::Matrix3d R = random_rotation(rng);
    Eigen::Vector3d a(u(rng), u(rng), u(rng));
    a.normalize();
    const double delta = 3.0 * std::abs(u(rng));
    const Eigen::Matrix3d Rd = rotation_exp<double>(delta * a) * R;
    UnitQuaternion<double> qd = unit_quaternion<double>(Rd);
    const UnitQuaternion<double> q = unit_quaternion<double>(R);
    continue_hemisphere(qd, q);  // the path keeps both on one hemisphere
    EXPECT_LT((orientation_error(qd, q) - std::sin(delta / 2) * a).norm(), 1e-12) << "δ = " << delta;
    EXPECT_LT(orientation_error(q, q).norm(), 1e-15);
  }
}

TEST(OrientationError, DrivesTheOrientationToTheDesiredOne) {
  // Ṙ = S(ω) R with ω = ω_d + K e_O (the orientation rows of the first-order CLIK) tracks the
  // path: the error decays from 0.5 rad to what an Euler step of 1e-3 s leaves (O(h)).
  const Fixture f(0.4);
  Eigen::Matrix3d R = rotation_exp<double>(Eigen::Vector3d(0.0, 0.5, 0.0)) * f.R[0];
  UnitQuaternion<double> previous = unit_quaternion<double>(R);
  const double K = 50.0, h = 1e-3;
  double worst_late = 0.0;
  for (double t = 0.0; t < 5.0; t += h) {
    const OrientationSample s = f.path.evaluate(t);
    UnitQuaternion<double> q = unit_quaternion<double>(R), qd = unit_quaternion<double>(s.rotation);
    continue_hemisphere(q, previous);
    continue_hemisphere(qd, q);
    previous = q;
    const Eigen::Vector3d e = orientation_error(qd, q);
    if (t > 0.5) worst_late = std::max(worst_late, e.norm());
    R = rotation_exp<double>(h * (s.angular_velocity + K * e)) * R;
  }
  // Measured 1.2e-4 after 0.5 s; the lag of this Euler loop is of order h |ω̇_d|max / K
  // ≈ 1e-3 · 10 / 50 = 2e-4. Without the feedback (K = 0) the initial sin(0.25) = 0.25 stays.
  EXPECT_LT(worst_late, 1e-3);
}

}  // namespace
}  // namespace robotune
