#pragma once
//! Identification data: time, joint positions and torques, and (given or estimated) joint
//! velocities and accelerations. CSV logs have the header `t, q1..q4, tau1..tau4` and
//! optionally `qd1..qd4, qdd1..qdd4`, in any column order.

#include <string>
#include <vector>

#include "robotune/types.hpp"

namespace robotune {

//! The row limit of a log: one hour at 1 kHz (3.6·10⁶ rows), with margin.
inline constexpr std::size_t kMaxLogRows = 4000000;

//! The shortest time step of a log without derivative columns [s] (1 MHz).
inline constexpr double kMinLogStep = 1e-6;

struct IdentificationData {
  std::vector<double> t;
  std::vector<Vector<double, 4>> q, qd, qdd, tau;
  bool has_derivatives = false;  //!< qd and qdd are filled
  std::size_t size() const { return t.size(); }
};

//! Loads a CSV log; bad logs (missing columns, NaN/Inf, time not increasing, too few
//! samples for `min_samples`) are errors naming the file, row and column.
IdentificationData load_data_csv(const std::string& path, std::size_t min_samples);

//! Writes t, q1..4, tau1..4 and, when present, qd1..4, qdd1..4.
void write_data_csv(const std::string& path, const IdentificationData& data);

//! Second-order Butterworth low-pass, run forward and backward (zero phase), with the
//! signal reflected at both ends; `cutoff` [Hz], `rate` [Hz].
std::vector<double> zero_phase_lowpass(const std::vector<double>& x, double cutoff, double rate);

//! Fills qd, qdd from q by the zero-phase low-pass (cutoff [Hz]) and central differences
//! (one-sided at the ends); τ is filtered with the same filter so that both keep the same
//! amplitude response. The first and last 2 / cutoff seconds, where the filter's end
//! effects spoil q̈, are dropped. Requires a uniform time step.
void estimate_derivatives(IdentificationData& data, double cutoff);

//! For a log with exact joint velocities (q, q̇, τ): fills q̈ by central differences of q̇,
//! q̈_k = (q̇_{k+1} − q̇_{k−1}) / 2h (error h² q⁽⁴⁾/6), and drops the first and last samples.
//! Requires a uniform time step.
void differentiate_logged_velocity(IdentificationData& data);

}  // namespace robotune
