#pragma once
//! Trapezoidal velocity timing law of one segment: s(τ) from 0 to L over τ ∈ [0, T] with
//! constant acceleration a for the blend time tc, cruise at ṡ = a tc, and constant
//! deceleration for the last tc (Siciliano et al., §4.2.1):
//!
//!   s(τ) = ½ a τ²                  0 ≤ τ ≤ tc
//!        = a tc (τ − tc/2)          tc ≤ τ ≤ T − tc
//!        = L − ½ a (T − τ)²         T − tc ≤ τ ≤ T
//!
//! with tc = T/2 − ½ √((T² a − 4 L)/a), which needs a ≥ 4 L / T² (k = a T² / (4 L) ≥ 1).

namespace robotune {

//! Position, velocity and acceleration of a timing law at one instant.
struct ProfileSample {
  double s = 0.0;    //!< travelled length [m or rad]
  double sd = 0.0;   //!< ṡ
  double sdd = 0.0;  //!< s̈
};

class TrapezoidalProfile {
 public:
  TrapezoidalProfile() = default;

  //! From the acceleration factor k ≥ 1 (a = 4 k L / T²); L ≥ 0, T > 0.
  static TrapezoidalProfile from_acceleration_factor(double length, double duration, double k);
  //! From the cruise velocity v ∈ (L/T, 2L/T].
  static TrapezoidalProfile from_cruise_velocity(double length, double duration, double v);
  //! From the blend time tc ∈ (0, T/2].
  static TrapezoidalProfile from_blend_time(double length, double duration, double tc);

  //! s, ṡ, s̈ at τ (clamped: 0 before the start, L after the end).
  ProfileSample evaluate(double tau) const;

  double length() const { return length_; }
  double duration() const { return duration_; }
  double acceleration() const { return accel_; }
  double blend_time() const { return blend_; }
  double cruise_velocity() const { return accel_ * blend_; }

 private:
  TrapezoidalProfile(double length, double duration, double accel, double blend)
      : length_(length), duration_(duration), accel_(accel), blend_(blend) {}
  double length_ = 0.0, duration_ = 1.0, accel_ = 0.0, blend_ = 0.5;
};

}  // namespace robotune
