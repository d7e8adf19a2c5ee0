#pragma once
//! Estimating the base parameters π from identification data, τ_k = Y(q_k, q̇_k, q̈_k) π:
//!
//! - `estimate_least_squares`: the ordinary (row-weighted) linear least-squares solution by
//!   Eigen's column-pivoting Householder QR, the baseline;
//! - `estimate_ceres`: Ceres on the same residuals with a selectable robust loss (none,
//!   Huber, Cauchy) and, optionally, physical consistency: bounds that keep masses,
//!   inertias and friction non-negative, and a check that B̂ ≻ 0 over the joint range.
//!
//! Residuals are weighted by 1/σ_j (σ_j the torque noise of joint j, or 1); standard
//! deviations come from the covariance (Wᵀ W)⁻¹ scaled by the residual variance
//! (Ceres' Covariance for the Ceres estimate).

#include <string>
#include <vector>

#include "robotune/identification/data_log.hpp"
#include "robotune/identification/robust_loss.hpp"
#include "robotune/model/scara.hpp"

namespace robotune {

using BaseVector = Vector<double, ScaraModel<double>::kNumBaseParameters>;

struct EstimationSettings {
  RobustLoss loss = RobustLoss::kNone;
  double loss_scale = 1.0;         //!< robust-loss scale, in weighted residual units
  bool physically_consistent = false;
  Vector<double, 4> torque_sigma = Vector<double, 4>::Ones();  //!< row weights 1/σ_j
  int max_iterations = 100;
};

struct EstimationResult {
  bool success = false;
  std::string method;           //!< "qr" or "ceres"
  std::string message;          //!< the solver's own report line
  BaseVector pi = BaseVector::Zero();
  BaseVector std_dev = BaseVector::Zero();
  double condition_number = 0.0;             //!< of the column-scaled weighted regressor
  std::vector<int> poorly_excited;           //!< parameters with relative std dev > 10 %
  double residual_rms = 0.0;                 //!< weighted residual RMS
  int iterations = 0;
  double initial_cost = 0.0;                 //!< Ceres' cost ½‖r‖² at its starting point
  double final_cost = 0.0;                   //!< and at the solution (same residuals)
  bool physically_consistent = false;        //!< B̂ ≻ 0 over the joint range, bounds hold
  double solve_time_s = 0.0;
  std::string brief_report() const;
};

//! Whether B(q) of a model with base parameters π is positive definite for θ2 over its
//! range (B depends on θ2 alone).
bool inertia_positive_definite(const ScaraModel<double>& kinematics, const BaseVector& pi);

EstimationResult estimate_least_squares(const ScaraModel<double>& kinematics,
                                        const IdentificationData& data,
                                        const EstimationSettings& settings);

EstimationResult estimate_ceres(const ScaraModel<double>& kinematics,
                                const IdentificationData& data,
                                const EstimationSettings& settings);

//! RMS per joint of τ − Y π over the data.
Vector<double, 4> torque_prediction_rms(const ScaraModel<double>& kinematics,
                                        const IdentificationData& data, const BaseVector& pi);

}  // namespace robotune
