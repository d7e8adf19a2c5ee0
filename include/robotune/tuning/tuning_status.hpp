#pragma once
//! How a tuning run ended, in one vocabulary for every optimizer (NLopt, Ipopt, the SCARA's
//! tuning and the chains' box minimizer) and every output (`--json`'s `status`, bench.csv,
//! the reports). The solver's own words, where it has any, go beside it as a message.

#include <array>

#include "robotune/choice.hpp"

namespace robotune {

enum class TuningStatus {
  kSuccess,           //!< the solver's generic success (NLopt SUCCESS, Ipopt Solve_Succeeded)
  kConverged,         //!< a tolerance on the cost or the gains was met
  kAcceptable,        //!< Ipopt: solved to its acceptable level
  kStopValueReached,  //!< NLopt: the stop value was reached
  kMaxEvaluations,    //!< the evaluation budget ran out
  kMaxIterations,     //!< Ipopt: its iteration limit
  kMaxTime,           //!< NLopt: its time limit
  kRoundoffLimited,   //!< round-off limited the progress (the result is still usable)
  kInfeasible,        //!< Ipopt: the constraints look infeasible
  kRestorationFailed, //!< Ipopt: the restoration phase failed
  kStepError,         //!< Ipopt: error in the step computation
  kInvalidNumber,     //!< Ipopt: a non-finite value reached the solver
  kForcedStop,        //!< NLopt stopped by a callback that was not a stop request
  kInterrupted,       //!< a stop request (Ctrl-C): the best gains so far are the result
  kFailure,           //!< the solver or the cost failed (the message says how)
};

template <>
struct ChoiceNames<TuningStatus> {
  static constexpr std::array<ChoiceName<TuningStatus>, 15> kNames{{
      {TuningStatus::kSuccess, "success"},
      {TuningStatus::kConverged, "converged"},
      {TuningStatus::kAcceptable, "acceptable"},
      {TuningStatus::kStopValueReached, "stopval_reached"},
      {TuningStatus::kMaxEvaluations, "max_evaluations"},
      {TuningStatus::kMaxIterations, "max_iterations"},
      {TuningStatus::kMaxTime, "max_time"},
      {TuningStatus::kRoundoffLimited, "roundoff_limited"},
      {TuningStatus::kInfeasible, "infeasible"},
      {TuningStatus::kRestorationFailed, "restoration_failed"},
      {TuningStatus::kStepError, "step_error"},
      {TuningStatus::kInvalidNumber, "invalid_number"},
      {TuningStatus::kForcedStop, "forced_stop"},
      {TuningStatus::kInterrupted, "interrupted"},
      {TuningStatus::kFailure, "failure"},
  }};
};

//! The solver met its own stopping test (success, converged, acceptable, stop value).
inline bool tuning_converged(TuningStatus s) {
  return s == TuningStatus::kSuccess || s == TuningStatus::kConverged || s == TuningStatus::kAcceptable ||
         s == TuningStatus::kStopValueReached;
}

//! The solver stopped with an error: its result is not a minimum it vouches for.
inline bool tuning_failed(TuningStatus s) {
  return s == TuningStatus::kFailure || s == TuningStatus::kInvalidNumber || s == TuningStatus::kStepError ||
         s == TuningStatus::kRestorationFailed;
}

}  // namespace robotune
