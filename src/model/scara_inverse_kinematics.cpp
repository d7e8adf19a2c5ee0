#include "robotune/types.hpp"
#include "robotune/model/scara_inverse_kinematics.hpp"

#include <cmath>
#include <sstream>

#include "robotune/error.hpp"

namespace robotune {
namespace {

const char* kJointNames[4] = {"theta1", "theta2", "d3", "theta4"};

std::string format_range(double lo, double hi) {
  std::ostringstream s;
  s << "[" << lo << ", " << hi << "]";
  return s.str();
}

// First joint of q outside the limits (−1 if none).
int first_violation(const JointLimits<4>& lim, const Vector<double, 4>& q, double tol) {
  for (int i = 0; i < 4; ++i)
    if (!lim.contains(i, q(i), tol)) return i;
  return -1;
}

}  // namespace

IkResult inverse_kinematics(const ScaraModel<double>& model, const Vector<double, 4>& x,
                            double tol) {
  IkResult result;
  const double a1 = model.a1(), a2 = model.a2();
  const auto& lim = model.joint_limits();
  const double px = x(0), py = x(1), pz = x(2), phi = x(3);
  std::ostringstream why;
  why.precision(6);

  const double d3 = model.d0() - pz;
  if (!lim.contains(2, d3, tol)) {
    why << "pz = " << pz << " m needs d3 = " << d3 << " m, outside the d3 limits "
        << format_range(lim.lower[2], lim.upper[2]) << " m";
    result.message = why.str();
    return result;
  }
  const double r2 = px * px + py * py;
  const double c2 = (r2 - a1 * a1 - a2 * a2) / (2.0 * a1 * a2);
  if (c2 > 1.0 + 1e-12 || c2 < -1.0 - 1e-12) {
    why << "the point (px, py) = (" << px << ", " << py << ") at radius " << std::sqrt(r2)
        << " m is outside the reachable annulus [" << std::abs(a1 - a2) << ", " << a1 + a2
        << "] m";
    result.message = why.str();
    return result;
  }
  const double c2c = std::max(-1.0, std::min(1.0, c2));
  const double s2abs = std::sqrt(std::max(0.0, 1.0 - c2c * c2c));
  std::string rejected;
  for (double sign : {-1.0, 1.0}) {
    if (sign > 0 && s2abs == 0.0) break;  // one solution at the singularity
    const double s2 = sign * s2abs;
    Vector<double, 4> q;
    q(1) = std::atan2(s2, c2c);
    q(0) = std::atan2(py, px) - std::atan2(a2 * s2, a1 + a2 * c2c);
    q(0) = std::remainder(q(0), 2.0 * kPi);
    q(2) = d3;
    q(3) = phi - q(0) - q(1);
    // θ4 is defined modulo 2π: bring it inside its limits if a multiple does.
    for (int k = 0; k < 3 && !lim.contains(3, q(3), tol); ++k)
      q(3) += (q(3) > lim.upper[3]) ? -2.0 * kPi : 2.0 * kPi;
    const int bad = first_violation(lim, q, tol);
    if (bad < 0) {
      result.solutions[result.count++] = q;
    } else {
      std::ostringstream r;
      r << (sign < 0 ? "elbow theta2<0" : "elbow theta2>0") << ": " << kJointNames[bad]
        << " = " << q(bad) << " outside " << format_range(lim.lower[bad], lim.upper[bad]);
      if (!rejected.empty()) rejected += "; ";
      rejected += r.str();
    }
  }
  if (result.count == 0)
    result.message = "no solution inside the joint limits (" + rejected + ")";
  return result;
}

Vector<double, 4> inverse_kinematics_near(const ScaraModel<double>& model,
                                          const Vector<double, 4>& x,
                                          const Vector<double, 4>& reference, double tol) {
  const IkResult ik = inverse_kinematics(model, x, tol);
  if (!ik.ok()) {
    std::ostringstream s;
    s << "target x = [" << x.transpose() << "] is unreachable: " << ik.message;
    throw Error(s.str());
  }
  int best = 0;
  for (int i = 1; i < ik.count; ++i)
    if ((ik.solutions[i] - reference).norm() < (ik.solutions[best] - reference).norm())
      best = i;
  return ik.solutions[best];
}

}  // namespace robotune
