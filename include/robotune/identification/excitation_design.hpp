#pragma once
//! Optimized excitation for identification (issue 14, item 3; Swevers et al., IEEE T-RA
//! 1997; Gautier and Khalil, 1992): per joint a finite Fourier series
//!
//!   q_i(t) = c_i + Σ_{l=1..H} ( a_il sin(l ω t) + b_il cos(l ω t) ),   ω = 2π / period,
//!
//! that starts and ends at rest: q̇(0) = Σ_l l ω a_il = 0 and q̈(0) = −Σ_l (l ω)² b_il = 0,
//! which fix a_i1 and b_i1 from the others (so H ≥ 2); the series is periodic, so it is at
//! rest at every multiple of the period too, about the centre c_i, which the design places
//! within half the position allowance of the joint's range centre. Its coefficients and
//! centres are chosen (minimize_in_box, derivative-free) to minimize the condition number of
//! the base regressor stacked over the period (2-norm, unit-norm columns), or to maximize
//! the log-determinant of its normalized information matrix: `starts` runs of the algorithm
//! (pagmo2's CMA-ES when built in, else NLopt's LN_SBPLX), one from each of the best random
//! draws, share the budget with a final LN_SBPLX polish of the best point (a tenth of it;
//! none when the algorithm is LN_SBPLX itself, NLopt is not built in or the budget is below
//! 400). The criterion has many local minima, and where a run ends depends on the seed: on
//! the Panda identification problem (period 4 s, 3 harmonics, 69 columns) the default runs
//! end at 18.9 to 23.9 with 10000 evaluations and at 18.1 to 24.2 with 20000 (seeds 1 to 5,
//! 7, 11, 23, 31 and 41 to 49), against random medians of 93 to 149. The velocity limit binds on
//! every joint at 4 s, so much of the range stays unused: longer periods give better designs
//! (about 14 at 6 s, 12 at 8 s) but their random draws gain more, so the ratio to the random
//! median falls.
//!
//! The regressor's columns are those the identification fits (`friction`, as
//! identification.friction): the chain's base parameters (kModel), without the Coulomb
//! ones (kViscous), with each joint's F_c+ and F_c− made one symmetric coefficient and a
//! torque offset per joint added (kCoulomb), or with both kept and the offset added
//! (kOffset). Its rows are not weighted: the identification
//! weights joint j's rows by 1/σ_τj, which changes the condition number only when the joints'
//! torque noise differs.
//!
//! The free variables are, per joint, the coefficients of harmonics 2..H (the first's follow
//! from the rest conditions) and the centre's shift from the centre of the joint's range (up
//! to half the position allowance). The runs minimize a smoothed condition number (the
//! eigenvalues' power means of order ±10 in place of the extremes), the polish and the choice
//! of the best point the condition number itself.
//!
//! Every candidate is first put inside the limits, so the optimizer's box needs no
//! constraints: each joint's amplitude is scaled so that q stays within range_fraction of
//! the half range about the range's centre (on either side of the shifted centre), |q̇|
//! within range_fraction of the velocity limit and |q̈| within the acceleration limit
//! (identification.acceleration_limit; robot files carry none), on a fine grid with the
//! bound on what a peak adds between grid points; then all joints' motion together,
//! amplitudes and centres' shifts, by the largest common factor (bisection) that keeps the
//! nominal model's torque within effort_fraction of the effort limit.

#include <array>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robotune/choice.hpp"
#include "robotune/identification/friction_fit.hpp"
#include "robotune/model/base_parameters.hpp"
#include "robotune/model/serial_chain.hpp"

namespace robotune {

//! What the excitation design optimizes (robotune excite --criterion).
enum class ExcitationCriterion { kCond, kLogdet };

template <>
struct ChoiceNames<ExcitationCriterion> {
  static constexpr std::array<ChoiceName<ExcitationCriterion>, 2> kNames{
      {{ExcitationCriterion::kCond, "cond"}, {ExcitationCriterion::kLogdet, "logdet"}}};
};

//! A Fourier excitation of n joints with H harmonics (row l − 1 of sine/cosine: harmonic l).
struct FourierExcitationCoefficients {
  double period = 4.0;     //!< [s]
  Eigen::VectorXd centre;  //!< c [rad or m]
  Eigen::MatrixXd sine, cosine;  //!< a, b: H × n
  int joints() const { return static_cast<int>(centre.size()); }
  int harmonics() const { return static_cast<int>(sine.rows()); }
  //! q, q̇, q̈ at t (analytic).
  void evaluate(double t, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd) const;
};

//! The excitation design's default algorithm: pagmo_cmaes when robotune is built with pagmo2,
//! else LN_SBPLX.
std::string default_excitation_algorithm();

struct ExcitationDesignSettings {
  double period = 4.0;               //!< identification.period [s]
  int harmonics = 3;                 //!< identification.harmonics, at least 2
  unsigned seed = 7;                 //!< identification.seed: the random draws and the optimizer's randomness
  double range_fraction = 0.7;       //!< share of the half range and velocity limit
  double effort_fraction = 0.6;      //!< share of the effort limit for the nominal torque
  //! Per joint |q̈| limit [rad/s² or m/s²] (identification.acceleration_limit); empty or
  //! infinite: none.
  Eigen::VectorXd acceleration_limit;
  ExcitationCriterion criterion = ExcitationCriterion::kCond;
  //! The friction the identification fits (identification.friction): the criterion's columns.
  FrictionFit friction = FrictionFit::kModel;
  int grid = 100;                    //!< points per period where the regressor is stacked
  int max_evaluations = 10000;       //!< the budget of all runs and the polish (identification.excite_evaluations)
  int starts = 4;                    //!< runs from the best random draws (identification.excite_starts)
  int random_draws = 10;             //!< random excitations of the same harmonics to compare with
  std::string algorithm = default_excitation_algorithm();  //!< a derivative-free minimize_in_box algorithm
};

struct ExcitationDesign {
  FourierExcitationCoefficients excitation;
  double condition_number = 0.0;  //!< of the optimized excitation (the 2-norm, unit-norm columns)
  double log_det = 0.0;           //!< log det of its normalized information matrix
  int parameters = 0;             //!< the criterion's columns: the fit's unknowns for `friction`
  //! The random draws (coefficients uniform in [−1, 1] / l about the range centres, then put
  //! inside the same limits), in draw order; the optimizer starts from the best of them.
  std::vector<double> random_condition_numbers;
  double median_random_condition_number = 0.0;
  //! Per joint the largest share used of each limit: |q − range centre| / (range_fraction ·
  //! half range),
  //! |q̇| / (range_fraction · velocity limit), |q̈| / acceleration limit, |τ| / (effort_fraction
  //! · effort) (0 where a limit is infinite).
  Eigen::VectorXd position_share, velocity_share, acceleration_share, effort_share;
  int evaluations = 0;
  int starts = 0;       //!< runs of the algorithm (fewer than asked when the budget holds fewer)
  std::string status;   //!< the polish's (else the last run's), in the tuning's words (converged, max_evaluations, …)
  double wall_time_s = 0.0;
};

//! The condition number (criterion kCond) or −log det (kLogdet) of `base`'s regressor of
//! `nominal` stacked on `grid` points of one period of `x`, columns scaled to unit norm; its
//! columns those the identification fits with `friction` (see the header's comment).
double excitation_criterion(const SerialChain<double>& nominal, const BaseParameterSet& base,
                            const FourierExcitationCoefficients& x, int grid, ExcitationCriterion criterion,
                            FrictionFit friction = FrictionFit::kModel);

//! Designs the excitation (see the header's comment). Errors name the key: fewer than 2
//! harmonics, a non-positive period, fractions outside (0, 1], an acceleration limit of
//! another length or ≤ 0, a torque at rest at the range centres above the effort share, a
//! budget too small for one run of the algorithm, a friction choice the chain's base
//! parameters do not allow (a Coulomb coefficient combined with others).
//! `progress` (optional) is called after each evaluation with the count and the best value.
ExcitationDesign design_optimal_excitation(const SerialChain<double>& nominal, const ExcitationDesignSettings& s,
                                           const std::function<void(int, double)>& progress = {});

//! The excitation file `robotune excite` writes and identification.excitation_file reads:
//! YAML with period, joint names, centre, sine and cosine (one list of n per harmonic).
void write_excitation_file(const std::string& path, const FourierExcitationCoefficients& x,
                           const std::vector<std::string>& joint_names, const std::string& comment);
//! Reads it for a robot with `joint_names`; other joints, a non-positive period, ragged or
//! non-finite coefficients are Errors naming the file, line and key.
FourierExcitationCoefficients load_excitation_file(const std::string& path, const std::vector<std::string>& joint_names);
//! Checks that x keeps `nominal` inside its joint limits on 1000 points a period: q within
//! [lower, upper], |q̇| within the velocity limit, the nominal model's |τ| within the effort
//! limit. An Error naming `source` (the file and the key), the joint, the time, the value and
//! the limit otherwise: a file designed for another robot or problem, or edited by hand.
void check_excitation_inside_limits(const SerialChain<double>& nominal, const FourierExcitationCoefficients& x,
                                    const std::string& source);
//! The rows of excitation.csv for a period and a step: `regular` rows at k · step, then one
//! at the period (at rest). When the step does not divide the period, the leftover joins the
//! last step when under half a step (a last step of up to 1.5 steps), else it is one more,
//! shorter step (no sliver of a step). Errors: a non-positive or non-finite period or step,
//! more rows than a log may have (kMaxLogRows).
struct ExcitationCsvLayout {
  double period = 0.0, step = 0.0;
  long long regular = 0, rows = 0;  //!< rows at k · step (k < regular), and all of them
  double last_step = 0.0;           //!< the step to the last row [s]
  bool uniform = true;              //!< last_step == step
};
ExcitationCsvLayout excitation_csv_layout(double period, double step);
//! One period of the excitation sampled every `step` seconds: t, q1..qn, qd1..qdn, qdd1..qdn,
//! from t = 0 to the period, laid out by excitation_csv_layout (its errors name `path`).
//! `robotune excite` refuses a step too coarse for the highest harmonic (fewer than 20 points
//! a cycle).
void write_excitation_csv(const std::string& path, const FourierExcitationCoefficients& x, double step);

}  // namespace robotune
