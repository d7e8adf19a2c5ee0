#pragma once
//! What a closed-loop simulation is asked to do (SimulationSettings) and what it returns
//! (SimulationResult: status, metrics, joint-limit excursion, optional log).

#include <sstream>
#include <string>
#include <vector>

#include "robotune/simulation/metrics.hpp"
#include "robotune/types.hpp"

namespace robotune {

//! kInterrupted: a stop request (SIGINT, SIGTERM; robotune/io/interrupt.hpp) ended the run.
enum class SimulationStatus { kOk, kDiverged, kJointLimit, kInterrupted };
const char* simulation_status_name(SimulationStatus s);

template <int N>
struct SimulationSettings {
  int sample_stride = 0;          //!< 0: continuous controller; m: ZOH every m grid steps
  bool saturate = true;           //!< clamp τ to the effort limits
  Vector<double, N> noise_q = Vector<double, N>::Zero();   //!< std dev on measured q
  Vector<double, N> noise_qd = Vector<double, N>::Zero();  //!< std dev on measured q̇
  unsigned seed = 1;              //!< noise seed
  bool stop_at_joint_limit = true;  //!< false: record the excursion and go on
  double divergence_threshold = 1e6;  //!< |q|, |q̇| above this is a runaway
  bool record_log = false;        //!< keep one LogRow per node
  CostWeights<N> cost;
};

//! One logged node (plain doubles).
template <int N>
struct LogRow {
  double t = 0.0;
  Vector<double, N> q_d, q, qd, e, ed, tau, x_d, x;
};

template <typename Scalar, int N>
struct SimulationResult {
  SimulationStatus status = SimulationStatus::kOk;
  std::string message;         //!< what stopped the run (empty when it ran to the end)
  double end_time = 0.0;       //!< last node reached [s]
  int steps = 0;               //!< grid steps taken
  Metrics<Scalar, N> metrics;
  int limit_joint = -1;        //!< first joint that left its limits (0-based), −1 if none
  double limit_time = 0.0;     //!< when [s]
  double limit_excursion = 0.0;  //!< largest distance outside the limits [rad or m]
  std::vector<LogRow<N>> log;

  bool ok() const { return status == SimulationStatus::kOk; }
  std::string brief_report() const {
    std::ostringstream s;
    s.precision(4);
    s << "simulation " << simulation_status_name(status) << " at t = " << end_time
      << " s: max |q~| = [";
    for (int i = 0; i < N; ++i) s << (i ? " " : "") << value_of(metrics.max_abs_joint_error(i));
    s << "], peak |tau| = [";
    for (int i = 0; i < N; ++i) s << (i ? " " : "") << value_of(metrics.peak_torque(i));
    s << "], cost = " << value_of(metrics.cost);
    if (limit_joint >= 0)
      s << "; joint " << limit_joint + 1 << " left its limits at t = " << limit_time
        << " s by " << limit_excursion;
    if (!message.empty()) s << "; " << message;
    return s.str();
  }
};

}  // namespace robotune
