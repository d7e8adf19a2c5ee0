#pragma once
//! What a CLIK run is asked to do (ClikSettings, its first-order ClikMethod) and what it
//! returns (ClikSample, ClikResult).

#include <array>
#include <sstream>
#include <string>
#include <vector>

#include "robotune/choice.hpp"
#include "robotune/types.hpp"

namespace robotune {

//! A first-order CLIK's law: the Jacobian inverse (q̇ = J_A⁻¹ (ẋ_d + K e)) or its transpose
//! (q̇ = J_Aᵀ K e). Named in problem files as clik.method.
enum class ClikMethod { kInverse, kTranspose };

template <>
struct ChoiceNames<ClikMethod> {
  static constexpr std::array<ChoiceName<ClikMethod>, 2> kNames{
      {{ClikMethod::kInverse, "inverse"}, {ClikMethod::kTranspose, "transpose"}}};
};

//! CLIK settings; gains are per operational-space component.
template <int N>
struct ClikSettings {
  using Method = ClikMethod;
  int order = 2;                                      //!< 1 or 2
  Method method = Method::kInverse;                   //!< first order only
  Vector<double, N> gain = Vector<double, N>::Constant(500.0);  //!< K [1/s]
  Vector<double, N> kp = Vector<double, N>::Constant(2500.0);   //!< K_P [1/s²]
  Vector<double, N> kd = Vector<double, N>::Constant(100.0);    //!< K_D [1/s]
  double step = 1e-3;                    //!< RK4 step [s]
  double singularity_threshold = 0.05;   //!< damped least squares below this measure
  double damping = 1e-4;                 //!< largest λ²
};

//! One CLIK sample.
template <int N>
struct ClikSample {
  double t = 0.0;                                  //!< [s]
  Vector<double, N> q, qd, qdd;                    //!< joint position, velocity, acceleration
  Vector<double, N> e, edot;                       //!< operational error and its rate
};

//! A CLIK run.
template <int N>
struct ClikResult {
  std::vector<ClikSample<N>> samples;
  Vector<double, N> max_abs_error = Vector<double, N>::Zero();  //!< max_t |e_i(t)|
  Vector<double, N> min_margin;  //!< smallest distance to a joint limit, per joint
  bool limits_violated = false;  //!< some joint left its limits
  int violation_joint = -1;      //!< first joint to leave its limits (0-based)
  double violation_time = 0.0;   //!< when it did [s]
  int damped_steps = 0;          //!< steps that used the damped least-squares inverse
  bool finite = true;            //!< false if the run produced NaN or Inf

  std::string brief_report() const {
    std::ostringstream s;
    s << "CLIK: " << samples.size() << " samples, max |e| = [" << max_abs_error.transpose()
      << "], min joint-limit margin = [" << min_margin.transpose() << "]";
    if (limits_violated)
      s << ", joint " << violation_joint + 1 << " left its limits at t = " << violation_time
        << " s";
    if (damped_steps > 0) s << ", " << damped_steps << " damped steps";
    if (!finite) s << ", DIVERGED (non-finite state)";
    return s.str();
  }
};

}  // namespace robotune
