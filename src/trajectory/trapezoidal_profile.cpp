#include "robotune/trajectory/trapezoidal_profile.hpp"

#include <cmath>
#include <sstream>

#include "robotune/error.hpp"

namespace robotune {
namespace {

void check_length_and_duration(double length, double duration) {
  if (!(duration > 0.0) || !std::isfinite(duration)) {
    std::ostringstream s;
    s << "trapezoidal profile: duration T = " << duration << " s must be > 0";
    throw Error(s.str());
  }
  if (!(length >= 0.0) || !std::isfinite(length)) {
    std::ostringstream s;
    s << "trapezoidal profile: length L = " << length << " must be >= 0";
    throw Error(s.str());
  }
}

}  // namespace

TrapezoidalProfile TrapezoidalProfile::from_acceleration_factor(double length, double duration,
                                                                double k) {
  check_length_and_duration(length, duration);
  if (!(k >= 1.0) || !std::isfinite(k)) {
    std::ostringstream s;
    s << "trapezoidal profile: acceleration factor k = " << k
      << " must be >= 1 (a >= 4 L / T^2, else the segment cannot be covered in T)";
    throw Error(s.str());
  }
  // tc = T/2 − ½ √((T² a − 4L)/a) with a = 4kL/T² simplifies to T/2 (1 − √((k−1)/k)).
  const double blend = 0.5 * duration * (1.0 - std::sqrt((k - 1.0) / k));
  const double accel = 4.0 * k * length / (duration * duration);
  return TrapezoidalProfile(length, duration, accel, blend);
}

TrapezoidalProfile TrapezoidalProfile::from_cruise_velocity(double length, double duration,
                                                            double v) {
  check_length_and_duration(length, duration);
  const double lo = length / duration, hi = 2.0 * length / duration;
  if (!(v > lo && v <= hi)) {
    std::ostringstream s;
    s << "trapezoidal profile: cruise velocity " << v << " must lie in (L/T, 2L/T] = (" << lo
      << ", " << hi << "]";
    throw Error(s.str());
  }
  // L = v (T − tc) gives tc = T − L/v, and a = v / tc.
  const double blend = duration - length / v;
  return TrapezoidalProfile(length, duration, v / blend, blend);
}

TrapezoidalProfile TrapezoidalProfile::from_blend_time(double length, double duration,
                                                       double tc) {
  check_length_and_duration(length, duration);
  if (!(tc > 0.0 && tc <= 0.5 * duration)) {
    std::ostringstream s;
    s << "trapezoidal profile: blend time tc = " << tc << " s must lie in (0, T/2] = (0, "
      << 0.5 * duration << "]";
    throw Error(s.str());
  }
  // L = a tc (T − tc).
  return TrapezoidalProfile(length, duration, length / (tc * (duration - tc)), tc);
}

ProfileSample TrapezoidalProfile::evaluate(double tau) const {
  ProfileSample p;
  if (tau <= 0.0) return p;
  if (tau >= duration_) {
    p.s = length_;
    return p;
  }
  const double a = accel_, tc = blend_;
  if (tau < tc) {
    p.s = 0.5 * a * tau * tau;
    p.sd = a * tau;
    p.sdd = a;
  } else if (tau <= duration_ - tc) {
    p.s = a * tc * (tau - 0.5 * tc);
    p.sd = a * tc;
  } else {
    const double r = duration_ - tau;
    p.s = length_ - 0.5 * a * r * r;
    p.sd = a * r;
    p.sdd = -a;
  }
  return p;
}

}  // namespace robotune
