#include "robotune/tuning/optimizer.hpp"

#include <algorithm>
#include <chrono>
#include <sstream>

#include "robotune/config.hpp"
#include "robotune/error.hpp"
#include "robotune/tuning/box_minimizer.hpp"
#include "io/yaml_reader.hpp"

namespace robotune {
namespace {

const std::vector<std::string> kNlopt{"LN_BOBYQA", "LN_COBYLA",  "LN_NELDERMEAD", "LN_SBPLX",
                                      "GN_CRS2_LM", "GN_ISRES",  "LD_LBFGS",      "LD_SLSQP",
                                      "LD_MMA"};

// A method of the box minimizer (pagmo2's) on the SCARA's objective: J / J(baseline) with the
// peak-command penalty over the gain space's box, from settings.x0 or the baseline.
class BoxOptimizer final : public Optimizer {
 public:
  explicit BoxOptimizer(std::string algorithm) : name_(std::move(algorithm)) {}
  std::string name() const override { return name_; }
  bool uses_gradient() const override { return false; }
  bool supports_constraints() const override { return false; }

  TuningResult minimize(TuningObjective& objective, const TuningSettings& settings) override {
    const auto start = std::chrono::steady_clock::now();
    objective.reset();
    objective.set_penalty(true);
    const GainSpace& space = objective.space();
    const double scale = 1.0 / objective.baseline_cost();
    const Eigen::VectorXd x0 = settings.x0.size() == space.size() ? settings.x0 : space.to_x(space.baseline());
    BoxMinimizerSettings box;
    box.algorithm = name_;
    box.max_evaluations = settings.max_evaluations;
    box.seed = settings.seed;
    box.relative_tolerance = settings.relative_tolerance;
    // A method that evaluates a whole generation (pso_gen) has all its scenarios spread at once.
    box.batch = [&](const std::vector<Eigen::VectorXd>& points) {
      std::vector<double> values;
      for (const TuningEvaluationResult& r : objective.evaluate_batch(points)) values.push_back(r.value * scale);
      return values;
    };
    TuningResult result;
    result.optimizer = name_;
    try {
      const BoxMinimizerResult r = minimize_in_box(
          [&](const Eigen::VectorXd& x) { return objective.evaluate(x).value * scale; }, space.lower(),
          space.upper(), x0, box, "");
      result.status = r.status;
      result.message = r.message;
    } catch (const TuningStopped&) {
      result.status = TuningStatus::kInterrupted;
    }
    finish_result(result, objective, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    return result;
  }

 private:
  std::string name_;
};

}  // namespace

std::vector<std::string> optimizer_names() {
  std::vector<std::string> out;
  if (ROBOTUNE_WITH_IPOPT) out.push_back("ipopt");
  if (ROBOTUNE_WITH_NLOPT) out.insert(out.end(), kNlopt.begin(), kNlopt.end());
  for (const std::string& name : pagmo_algorithms()) out.push_back(name);
  return out;
}

std::unique_ptr<Optimizer> make_optimizer(const std::string& name) {
  const bool nlopt_name = std::find(kNlopt.begin(), kNlopt.end(), name) != kNlopt.end();
#if ROBOTUNE_WITH_IPOPT
  if (name == "ipopt") return make_ipopt_optimizer();
#endif
#if ROBOTUNE_WITH_NLOPT
  if (nlopt_name) return make_nlopt_optimizer(name);
#endif
  const std::vector<std::string> pagmo = pagmo_algorithms();
  if (std::find(pagmo.begin(), pagmo.end(), name) != pagmo.end()) return std::make_unique<BoxOptimizer>(name);
  if (!ROBOTUNE_WITH_PAGMO && name.rfind("pagmo_", 0) == 0)
    throw Error("optimizer '" + name + "': this robotune was built without pagmo2 (ROBOTUNE_WITH_PAGMO=OFF)");
  if (name == "ipopt" || nlopt_name)
    throw Error("optimizer '" + name + "': this robotune was built without " +
                (nlopt_name ? "NLopt (ROBOTUNE_WITH_NLOPT=OFF)" : "Ipopt (ROBOTUNE_WITH_IPOPT=OFF)"));
  const std::vector<std::string> all = optimizer_names();
  std::string msg = "unknown optimizer '" + name + "'";
  const std::string hint = closest_match(name, all);
  if (!hint.empty()) msg += " (did you mean '" + hint + "'?)";
  msg += "; expected one of:";
  for (const auto& n : all) msg += " " + n;
  throw Error(msg);
}

void finish_result(TuningResult& r, const TuningObjective& objective, double wall_time_s) {
  r.baseline_cost = objective.baseline_cost();
  r.simulations = objective.simulations();
  r.gradient_evaluations = objective.gradient_evaluations();
  r.failed_evaluations = objective.failed_evaluations();
  r.failure_note = objective.first_failure();
  r.history = objective.history();
  r.wall_time_s = wall_time_s;
  if (objective.simulations() > 0 && objective.best_cost() < r.baseline_cost) {
    r.best_x = objective.best_x();
    r.best_cost = objective.best_cost();
    r.improved = true;
  } else {  // nothing better than the start: keep the baseline
    r.best_x = objective.space().to_x(objective.space().baseline());
    r.best_cost = r.baseline_cost;
  }
  r.best_gains = objective.space().to_gains(r.best_x.data());
}

std::string TuningResult::brief_report() const {
  std::ostringstream s;
  s.precision(4);
  s << optimizer << ": " << choice_name(status) << ", cost " << baseline_cost << " -> " << best_cost << " ("
    << (baseline_cost > 0 ? best_cost / baseline_cost : 1.0) << "x) in " << simulations
    << " simulations (" << gradient_evaluations << " with gradients), " << wall_time_s << " s";
  if (failed_evaluations > 0)
    s << "; " << failed_evaluations << " candidate(s) failed, first: " << failure_note;
  if (!message.empty()) s << "; " << message;
  return s.str();
}

}  // namespace robotune
