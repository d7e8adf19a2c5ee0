#pragma once
//! A tuning cost's evaluation split into one term per scenario, and where the terms are
//! computed: on threads of this process or, through a ScenarioDistributor, elsewhere (the
//! CLI's: the ranks of mpirun). Both tuning costs split this way: a robot file's
//! (ChainTuningCost, pipeline/chain_pipeline.hpp) and the SCARA's (TuningObjective,
//! tuning/objective.hpp). Each reduces the terms in scenario order, so that its cost and
//! gradient do not depend on where each term ran.

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace robotune {

//! One scenario's part of an evaluation of a tuning cost: its cost (a robot file's: J_s with
//! the peak-command penalty, or what it ran when its closed loop failed, the failure penalty
//! left to the reduction; the SCARA's: see TuningObjective::scenario_terms) and, when the
//! evaluation takes the gradient, its derivatives with respect to the point's coordinates.
struct ScenarioTerm {
  double cost = 0.0;
  Eigen::VectorXd gradient;  //!< ∂cost/∂x; empty without the gradient
  bool failed = false;
  std::string note;          //!< why its closed loop failed
  //! Further numbers of the scenario that its cost reduces by a rule of its own (the SCARA's
  //! peak command per joint); empty for a robot file's cost.
  Eigen::VectorXd extras;
  //! ∂extras/∂x, one row per extra, with the gradient (else empty).
  Eigen::MatrixXd extras_gradient;
};

//! Runs the listed scenarios (indices into the scenario set) here, at the point and with or
//! without the gradient of the evaluation it was made for; the terms in the indices' order.
using ScenarioRunner = std::function<std::vector<ScenarioTerm>(const std::vector<int>& indices)>;

//! Where the scenarios of one evaluation of the tuning cost run: given the point x, whether
//! the gradient is asked for, the number of scenarios and a runner of scenarios here, it
//! returns the terms of every scenario in scenario order, wherever it had them computed (the
//! CLI's: the ranks of mpirun). The cost and its gradient are then reduced from the terms in
//! scenario order (reduce_scenario_terms), so they are bit-identical wherever each term ran.
//! A batch of B points (ChainTuningCost::evaluate_batch, TuningObjective::evaluate_batch: a
//! population's generation) goes
//! through the same distributor as one evaluation of B × S (point, scenario) pairs: x holds
//! the B points one after the other and pair p is scenario p mod S of point p / S. A batch
//! never asks for the gradient (its derivative-free method has no use for it). An empty x is
//! the cost's baseline, the controller section's gains (which need not be a point of the
//! box: a log-scale gain's round trip through the coordinates can move its last bit), never
//! with the gradient: the tuning's set-up spreads its baseline scenarios so.
//! It may throw Interrupted (a rank was stopped) or an Error.
using ScenarioDistributor = std::function<std::vector<ScenarioTerm>(const Eigen::VectorXd& x, bool gradient,
                                                                    int scenarios, const ScenarioRunner& here)>;

//! The scenarios of each evaluation on up to `threads` threads of this process (thread w
//! runs the scenarios i with i mod threads = w); what a tuning cost uses when it has no other
//! distributor (evaluation_threads(): `--threads N`, one per core by default). What a thread throws is rethrown (the first
//! thread's first).
ScenarioDistributor scenario_threads(int threads);

//! The terms of the listed (point, scenario) pairs of a batch (see ScenarioDistributor):
//! `points` holds the batch's points of `dimension` coordinates one after the other, each
//! with `scenarios` scenarios; `terms_at(x, indices)` computes the terms of the listed
//! scenarios at one point. Consecutive pairs of one point go to it together; the terms come
//! back in the pairs' order. Throws Error on a pair out of range.
std::vector<ScenarioTerm> batch_scenario_terms(
    const Eigen::VectorXd& points, int dimension, int scenarios, const std::vector<int>& pairs,
    const std::function<std::vector<ScenarioTerm>(const Eigen::VectorXd& x, const std::vector<int>& indices)>&
        terms_at);

//! A robot file's J from the terms of every scenario, in scenario order (a failed term's
//! cost must already carry its failure penalty: ChainTuningCost adds it first): their mean (each term times 1/S,
//! summed from the first; with the gradient, the value and each derivative alike) or the
//! worst (the first largest), and its gradient into *gradient when it is not null (the terms
//! must then carry theirs). The same arithmetic as one process's loop over the scenarios,
//! so a distributed evaluation equals the serial one bit for bit. Throws Error on an empty
//! list or on terms without the gradient asked for.
double reduce_scenario_terms(const std::vector<ScenarioTerm>& terms, bool worst, Eigen::VectorXd* gradient);

}  // namespace robotune
