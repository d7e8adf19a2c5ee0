#include "robotune/clik/problem_clik.hpp"

#include "robotune/error.hpp"
#include "robotune/io/csv.hpp"
#include "robotune/model/scara_inverse_kinematics.hpp"
#include "robotune/trajectory/problem_path.hpp"

namespace robotune {

Vec4 clik_start(const Problem& problem) {
  const ScaraModel<double> model = nominal_model(problem);
  const ViaPointPath<4> path = operational_path(problem, model);
  const IkResult ik = inverse_kinematics(model, path.evaluate(0.0).position);
  if (!ik.ok()) throw Error(problem.source + ": the path's start is unreachable: " + ik.message);
  return ik.solutions[0];
}

ClikResult<4> run_problem_clik(const Problem& problem, const ClikSettings<4>& settings) {
  if (problem.trajectory.space != PathSpace::kOperational)
    throw Error(problem.source + ": CLIK needs an operational-space trajectory (trajectory.space"
                " is '" + choice_name(problem.trajectory.space) + "')");
  const ScaraModel<double> model = nominal_model(problem);
  const ViaPointPath<4> path = operational_path(problem, model);
  return run_clik(model, path, settings, clik_start(problem), problem.trajectory.duration,
                  problem.trajectory.sample_step);
}

void write_clik_csv(const std::string& path, const ClikResult<4>& result) {
  std::vector<std::string> header{"t"};
  for (const char* p : {"q", "qd", "qdd", "e"})
    for (const auto& c : numbered_columns(p, 4)) header.push_back(c);
  write_csv(path, header, [&](CsvWriter& w) {
    for (const auto& s : result.samples) {
      w << s.t << s.q << s.qd << s.qdd << s.e;
      w.end_row();
    }
  });
}

}  // namespace robotune
