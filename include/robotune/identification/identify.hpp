#pragma once
//! Identification of a problem's plant: generate (or load) data, estimate the base
//! parameters with Ceres (and the QR baseline), validate on a second trajectory, and
//! compare closed-loop control on the identified model with the nominal and exact ones.

#include <string>
#include <vector>

#include "robotune/identification/data_log.hpp"
#include "robotune/identification/estimator.hpp"
#include "robotune/identification/excitation.hpp"
#include "robotune/problem/problem.hpp"

namespace robotune {

//! Simulates the plant tracking the section's excitation (seed path or Fourier series)
//! for `duration` and logs what sensors give: q and τ with measurement noise (seed `seed`)
//! and the exact q̇. With noisy q, q̇ and q̈ are estimated from q by the zero-phase filter;
//! with exact q, q̈ comes from central differences of q̇. No model evaluation fills the log.
IdentificationData generate_identification_data(const Problem& problem,
                                                const IdentificationSection& section,
                                                double duration, unsigned seed);

//! The closed-loop cost of one controller on the identified, nominal and exact models.
struct ClosedLoopComparison {
  std::string controller;  //!< "robust" or "inverse-dynamics"
  double identified = 0.0, nominal = 0.0, exact = 0.0;  //!< metrics cost of each
  Vector<double, 4> identified_max_error, nominal_max_error, exact_max_error;
};

struct IdentificationReport {
  EstimationResult estimate;           //!< Ceres
  EstimationResult baseline;           //!< QR least squares
  bool generated = false;              //!< the data were simulated (the truth is known)
  BaseVector truth = BaseVector::Zero();
  BaseVector relative_error = BaseVector::Zero();
  Vector<double, 4> validation_rms_torque = Vector<double, 4>::Zero();
  std::size_t samples = 0;
  IdentificationData data;             //!< the data the estimate used
  IdentificationData validation;       //!< the data it was validated on (never fitted)
  std::string validation_source;       //!< a simulated trajectory, or the held-out end of a log
  std::vector<ClosedLoopComparison> closed_loop;
  ScaraModel<double> model;            //!< the identified controller model
  std::string brief_report() const;
};

//! Identifies the problem's plant from `data_path` (a CSV log) or, when it is empty, from
//! generated data; `closed_loop` also runs the seed scenario on the identified model. A
//! log is fitted on its first 80 % and validated on the held-out last 20 %; generated data
//! are validated on a second simulated trajectory.
IdentificationReport identify(const Problem& problem, const IdentificationSection& section,
                              const std::string& data_path, bool closed_loop);

}  // namespace robotune
