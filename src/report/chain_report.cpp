#include "robotune/report/chain_report.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "html.hpp"
#include "robotune/error.hpp"
#include "robotune/io/atomic_file.hpp"
#include "robotune/io/gnuplot.hpp"
#include "robotune/tuning/chain_gain_space.hpp"

namespace robotune {
namespace {

using report_html::num;

std::string q(const std::string& s) { return gnuplot_quote(s); }

// The 1-based (gnuplot) column of every name in the first line of a CSV file.
std::map<std::string, int> csv_columns(const std::string& file) {
  std::ifstream in(file);
  std::string header;
  if (!in || !std::getline(in, header)) throw Error(file + ": cannot read the run's file for its figures");
  std::map<std::string, int> out;
  std::stringstream s(header);
  int k = 0;
  for (std::string name; std::getline(s, name, ',');) out[name] = ++k;
  return out;
}

bool has_file(const std::string& file) { return std::ifstream(file).good(); }

const std::vector<JointDescription>& joints_of(const Problem& p) { return p.robot.file->chain.joints; }

bool prismatic(const JointDescription& j) { return j.type == JointType::kPrismatic; }

// "3 (elbow_joint)", or "3" when the file names its joints joint1, joint2, … (a DH table).
std::string joint_label(const Problem& p, int i) {
  const std::string& name = joints_of(p)[static_cast<std::size_t>(i)].name;
  const std::string number = std::to_string(i + 1);
  return name == "joint" + number ? number : number + " (" + name + ")";
}

std::string unit(const JointDescription& j, const char* revolute, const char* linear) {
  return prismatic(j) ? linear : revolute;
}

// Index of the largest entry (0 when empty).
int argmax(const std::vector<double>& v) {
  return v.empty() ? 0 : static_cast<int>(std::max_element(v.begin(), v.end()) - v.begin());
}

// plot '<file>' every ::1 using <x>:<expr> with lines ... for each joint (`expr` gets the
// joint's 0-based index and its column).
template <typename Expr>
std::string joint_curves(const Problem& p, const std::string& file, int x_column, int first_column, Expr expr) {
  std::ostringstream b;
  const int n = static_cast<int>(joints_of(p).size());
  for (int i = 0; i < n; ++i)
    b << (i ? ", " : "") << q(file) << " every ::1 using " << x_column << ":" << expr(i, first_column + i)
      << " with lines lw 1.5" << gnuplot_line_style(i) << " title " << q("joint " + joint_label(p, i));
  return b.str();
}

std::string column(int c) { return std::to_string(c); }

std::vector<Figure> plot_path(const Problem& p, const ChainPipelineSummary& s, const std::string& dir) {
  const std::string plan = join_path(dir, "plan.csv");
  if (!has_file(plan)) return {};
  const auto c = csv_columns(plan);
  std::vector<Figure> figs;
  if (!c.count("px")) {  // a joint-space path
    const int n = static_cast<int>(joints_of(p).size());
    std::ostringstream b;
    b << "set datafile separator ','\nset title 'Joint-space via-point path'\nset xlabel 't [s]'\n"
      << "set ylabel 'q [rad or m]'\nset key outside right\nplot "
      << joint_curves(p, plan, 1, c.at("q1"), [](int, int col) { return column(col); }) << "\n";
    figs.push_back(render_report_figure(dir, "path_joints", "Joint-space path",
                                        "The planned joint positions of the " + std::to_string(n) +
                                            " joints; arrival at the last via point at " +
                                            num(s.arrival_time) + " s.",
                                        b.str()));
    return figs;
  }
  const std::string wp = report_data_file(dir, "waypoints");
  write_file_atomically(wp, [&](std::ostream& out) {
    out << "# px py pz index\n";
    for (std::size_t j = 0; j < p.chain.waypoints.size(); ++j) {
      const Vec3& w = p.chain.waypoints[j].position;
      out << w(0) << " " << w(1) << " " << w(2) << " " << j << "\n";
    }
  });
  std::ostringstream b3;
  b3 << "set datafile separator ','\nset title 'Tool path and its waypoints (world frame)'\n"
     << "set xlabel 'px [m]'\nset ylabel 'py [m]'\nset zlabel 'pz [m]' rotate parallel\n"
     << "set view 60,35\nset ticslevel 0\nset key top left\n"
     << "splot " << q(plan) << " every ::1 using " << c.at("px") << ":" << c.at("py") << ":" << c.at("pz")
     << " with lines lw 2 title 'path', " << q(wp) << " using 1:2:3 with points pt 7 ps 1.5 title 'waypoints', "
     << q(wp) << " using 1:2:3:(sprintf('p%d', $4)) with labels offset 1.5,1 notitle\n";
  std::string caption = "The trapezoidal via-point path of the tool in the world frame with its waypoints.";
  double widest = 0.0;
  std::string list;
  for (std::size_t j = 1; j + 1 < s.closest_approach.size(); ++j) {
    widest = std::max(widest, s.closest_approach[j]);
    list += (list.empty() ? "" : ", ") + num(s.closest_approach[j], 3);
  }
  if (s.closest_approach.size() >= 3)
    caption += widest < 1e-9 ? " It passes through every intermediate waypoint."
                             : " Closest approach to the intermediate waypoints: " + list + " m.";
  figs.push_back(render_report_figure(dir, "path_3d", "Tool path", caption, b3.str()));

  std::ostringstream bp;
  bp << "set datafile separator ','\nset multiplot layout 2,1 title 'Desired tool pose against time'\n"
     << "set xlabel 't [s]'\nset key outside right\n"
     << "set arrow 1 from " << s.arrival_time << ", graph 0 to " << s.arrival_time << ", graph 1 nohead dt 2\n"
     << "set ylabel 'position [m]'\nplot ";
  int k = 0;
  for (const char* a : {"px", "py", "pz"})
    bp << (k ? ", " : "") << q(plan) << " every ::1 using 1:" << c.at(a) << " with lines lw 2"
       << gnuplot_line_style(k) << " title " << q(a), ++k;
  bp << "\n";
  std::string pose_caption = "Tool position";
  if (c.count("qw")) {
    bp << "set ylabel 'unit quaternion'\nplot ";
    k = 0;
    for (const char* a : {"qw", "qx", "qy", "qz"})
      bp << (k ? ", " : "") << q(plan) << " every ::1 using 1:" << c.at(a) << " with lines lw 2"
         << gnuplot_line_style(k) << " title " << q(a), ++k;
    bp << "\n";
    pose_caption += " and orientation (a unit quaternion kept in one hemisphere)";
  }
  bp << "unset multiplot\n";
  figs.push_back(render_report_figure(dir, "path_pose", "Desired tool pose",
                                      pose_caption + " of the planned path; the dashed line marks the arrival at " +
                                          num(s.arrival_time) + " s.",
                                      bp.str(), 1000, 700));
  return figs;
}

std::vector<Figure> plot_clik(const Problem& p, const ChainPipelineSummary& s, const std::string& dir) {
  const std::string clik = join_path(dir, "clik.csv");
  if (!s.has_clik || !has_file(clik)) return {};
  const auto c = csv_columns(clik);
  const auto& joints = joints_of(p);
  std::vector<Figure> figs;
  // Joint positions as a fraction of each joint's range: the limits are 0 and 1 for all.
  bool all_finite = true;
  for (const JointDescription& j : joints) all_finite = all_finite && std::isfinite(j.lower) && std::isfinite(j.upper);
  std::ostringstream bq;
  bq << "set datafile separator ','\nset xlabel 't [s]'\nset key outside right\n";
  if (all_finite) {
    bq << "set title 'CLIK joint positions within their ranges'\nset ylabel '(q - lower) / (upper - lower)'\n"
       << "set yrange [-0.05:1.05]\nset arrow 1 from graph 0, first 0 to graph 1, first 0 nohead lw 2 lc rgb '#000000'\n"
       << "set arrow 2 from graph 0, first 1 to graph 1, first 1 nohead lw 2 lc rgb '#000000'\nplot "
       << joint_curves(p, clik, 1, c.at("q1"), [&](int i, int col) {
            const JointDescription& j = joints[static_cast<std::size_t>(i)];
            return "(($" + column(col) + " - (" + num(j.lower, 17) + ")) / " + num(j.upper - j.lower, 17) + ")";
          });
  } else {
    bq << "set title 'CLIK joint positions'\nset ylabel 'q [rad or m]'\nplot "
       << joint_curves(p, clik, 1, c.at("q1"), [](int, int col) { return column(col); });
  }
  bq << "\n";
  const auto& margins = s.joint_limit_margins;
  const int tight = static_cast<int>(std::min_element(margins.begin(), margins.end()) - margins.begin());
  std::string caption = "Joint positions from the " + std::string(s.clik_order == 2 ? "second" : "first") +
                        "-order CLIK (the controllers' setpoints)";
  if (all_finite) caption += ", as a fraction of each joint's range (the limits are 0 and 1)";
  if (!s.joint_limit_margins.empty()) {
    caption += ". The smallest margin to a limit is " + num(s.min_joint_limit_margin, 3) + " " +
               unit(joints[static_cast<std::size_t>(tight)], "rad", "m") + ", on joint " + joint_label(p, tight);
    if (s.redundancy > 0)
      caption += std::string("; the ") + (s.null_space ? "null-space motion is on" : "null-space motion is off") +
                 ", and without it the smallest margin would be " +
                 num(s.min_joint_limit_margin_without_null_space, 3) +
                 (s.min_joint_limit_margin_without_null_space < 0 ? " (past a limit)" : "");
  }
  if (s.limits_violated) caption += "; a joint leaves its range";
  figs.push_back(render_report_figure(dir, "clik_joints", "CLIK joint positions", caption + ".", bq.str(), 1100, 650));

  // A position-only task has no orientation error to show (the CLIK does not compute one).
  const bool oriented = s.task != TaskKind::kPosition;
  std::ostringstream be;
  be << "set datafile separator ','\nset title 'CLIK tool errors along the path'\nset xlabel 't [s]'\n"
     << "set ylabel 'error'\nset logscale y\nset format y '%.0e'\nset key top right\n"
     << "plot " << q(clik) << " every ::1 using 1:($" << c.at("position_error")
     << " > 0 ? $" << c.at("position_error") << " : 1/0) with lines lw 2 title 'position [m]'";
  if (oriented)
    be << ", " << q(clik) << " every ::1 using 1:($" << c.at("orientation_error") << " > 0 ? $"
       << c.at("orientation_error") << " : 1/0) with lines lw 2 title 'orientation (angle of R_d^T R) [rad]'";
  be << "\n";
  figs.push_back(render_report_figure(
      dir, "clik_errors", "CLIK tool errors",
      std::string(oriented ? "Position and orientation error" : "Position error") +
          " of the CLIK's tool against the desired path: at most " + num(s.clik_max_position_error, 3) + " m" +
          (oriented ? " and " + num(s.clik_max_orientation_error, 3) + " rad" : std::string()) +
          (s.damped_steps > 0 ? "; damped least squares acted on " + std::to_string(s.damped_steps) + " steps" : "") +
          ".",
      be.str()));
  return figs;
}

std::vector<Figure> plot_control(const Problem& p, const ChainPipelineSummary& s, const std::string& dir) {
  std::vector<const ChainCaseSummary*> cases;
  for (const ChainCaseSummary& k : s.cases)
    if (has_file(join_path(dir, "log_" + k.name + ".csv"))) cases.push_back(&k);
  if (cases.empty()) return {};
  const auto& joints = joints_of(p);
  const int rows = static_cast<int>(cases.size());
  std::ostringstream be, bt;
  be << "set datafile separator ','\nset multiplot layout " << rows << ",1 title 'Joint position errors q_d - q'\n"
     << "set xlabel 't [s]'\nset ylabel 'error [rad or m]'\nset format y '%.1e'\nset key outside right font ',8'\n";
  bt << "set datafile separator ','\nset multiplot layout " << rows << ",1 title 'Joint torques'\n"
     << "set xlabel 't [s]'\nset key outside right font ',8'\n";
  bool all_limited = true;
  for (const JointDescription& j : joints) all_limited = all_limited && std::isfinite(j.effort_limit) && j.effort_limit > 0;
  bt << (all_limited ? "set ylabel 'tau / effort limit'\nset yrange [-1.05:1.05]\n" : "set ylabel 'tau [N m or N]'\n");
  std::string error_caption = "Joint position errors of each control case; peak |q̃| and the joint where it is largest:";
  std::string torque_caption = std::string("Applied joint torques") +
                               (all_limited ? " as a fraction of each joint's effort limit" : "") +
                               "; the highest peak and its joint:";
  for (const ChainCaseSummary* k : cases) {
    const std::string log = join_path(dir, "log_" + k->name + ".csv");
    const auto c = csv_columns(log);
    be << "set title " << q(k->name) << "\nplot "
       << joint_curves(p, log, 1, c.at("e1"), [](int, int col) { return column(col); }) << "\n";
    bt << "set title " << q(k->name) << "\nplot "
       << joint_curves(p, log, 1, c.at("tau1"), [&](int i, int col) {
            return all_limited ? "($" + column(col) + " / " + num(joints[static_cast<std::size_t>(i)].effort_limit, 17) + ")"
                               : column(col);
          })
       << "\n";
    const int worst = argmax(k->max_abs_joint_error);
    error_caption += " " + k->name + " " +
                     (k->max_abs_joint_error.empty() ? std::string("-")
                                                     : num(k->max_abs_joint_error[static_cast<std::size_t>(worst)], 3) +
                                                           " (joint " + joint_label(p, worst) + ")");
    if (k->status != "ok") error_caption += " [" + k->status + (k->message.empty() ? "" : ": " + k->message) + "]";
    error_caption += ";";
    std::vector<double> ratio;
    for (std::size_t i = 0; i < k->peak_torque.size(); ++i)
      ratio.push_back(all_limited ? k->peak_torque[i] / joints[i].effort_limit : k->peak_torque[i]);
    const int top = argmax(ratio);
    if (!ratio.empty())
      torque_caption += " " + k->name + " " +
                        (all_limited ? num(100.0 * ratio[static_cast<std::size_t>(top)], 3) + " %"
                                     : num(ratio[static_cast<std::size_t>(top)], 3)) +
                        " (joint " + joint_label(p, top) + ");";
  }
  be << "unset multiplot\n";
  bt << "unset multiplot\n";
  error_caption.back() = '.';
  torque_caption.back() = '.';
  return {render_report_figure(dir, "control_position_errors", "Joint position errors", error_caption, be.str(), 1100,
                               260 * rows + 80),
          render_report_figure(dir, "control_torques", "Joint torques", torque_caption, bt.str(), 1100, 260 * rows + 80)};
}

// A log has no truth: its figure shows each base parameter's relative standard deviation.
std::vector<Figure> plot_log_identification(const ChainPipelineSummary& s, const std::string& dir) {
  const std::string data = report_data_file(dir, "identification_parameters");
  int below = 0;
  write_file_atomically(data, [&](std::ostream& out) {
    out << "# index relative_std_dev poorly_excited\n";
    for (std::size_t i = 0; i < s.id_parameters.size(); ++i) {
      const ChainBaseParameter& b = s.id_parameters[i];
      const double r = std::isfinite(b.relative_std_dev) ? std::max(b.relative_std_dev, 1e-16) : 1e16;
      out << i + 1 << " " << r << " " << (b.poorly_excited ? 1 : 0) << "\n";
      below += b.relative_std_dev <= 0.01 ? 1 : 0;
    }
  });
  std::ostringstream b;
  b << "set title 'Identified base parameters: relative standard deviation'\n"
    << "set xlabel 'base parameter (index in the table)'\nset ylabel 'std dev / |estimate|'\n"
    << "set logscale y\nset format y '%.0e'\nset key top left\nset xrange [0:" << s.id_parameters.size() + 1 << "]\n"
    << "plot " << q(data) << " using 1:($3 == 0 ? $2 : 1/0) with impulses lw 3 lc rgb '#1f77b4' title 'well excited', "
    << q(data) << " using 1:($3 == 1 ? $2 : 1/0) with impulses lw 3 lc rgb '#bbbbbb' title 'poorly excited'\n";
  const std::string caption = "Relative standard deviation of each of the " + std::to_string(s.id_parameters.size()) +
                              " base parameters identified from " + s.id_log + " (a log has no truth); " +
                              std::to_string(below) + " are known to 1 % or better, " +
                              std::to_string(s.id_poorly_excited.size()) + " are poorly excited (above 10 %).";
  return {render_report_figure(dir, "identification_parameters", "Identified base parameters", caption, b.str(), 1100)};
}

// Measured torque against the identified model's prediction and the nominal model's on the
// validation samples (the held-out block of a log, or the second trajectory), one panel per joint.
std::vector<Figure> plot_validation_torque(const Problem& p, const ChainPipelineSummary& s, const std::string& dir) {
  const std::string file = join_path(dir, "validation_torque.csv");
  if (!has_file(file)) return {};
  const auto c = csv_columns(file);
  const int n = static_cast<int>(joints_of(p).size());
  std::ostringstream b;
  b << "set datafile separator ','\nset multiplot layout " << n << ",1 title 'Validation torque: measured, identified and nominal model'\n"
    << "set xlabel 't [s]'\nset key outside right font ',8'\n";
  std::string caption = std::string("Measured joint torque (raw), the identified model's prediction and the nominal "
                                    "model's (dashed: the controller's model before identification) on ") +
                        (s.id_from_log ? "the held-out samples of the log" : "the validation trajectory") +
                        "; RMS of the difference per joint (the nominal model's in parentheses):";
  for (int i = 0; i < n; ++i) {
    const std::string k = std::to_string(i + 1);
    b << "set ylabel " << q("tau" + k + " [" + unit(joints_of(p)[static_cast<std::size_t>(i)], "N m", "N") + "]")
      << "\nplot " << q(file) << " every ::1 using 1:" << c.at("tau" + k) << " with lines lw 1 lc rgb '#bbbbbb' title "
      << q("measured, joint " + joint_label(p, i)) << ", " << q(file) << " every ::1 using 1:" << c.at("tau_hat" + k)
      << " with lines lw 1.5 lc rgb '#d62728' title 'predicted'";
    if (c.count("tau_nominal" + k))
      b << ", " << q(file) << " every ::1 using 1:" << c.at("tau_nominal" + k)
        << " with lines lw 1 dt 2 lc rgb '#1f77b4' title 'nominal model'";
    b << "\n";
    const std::size_t j = static_cast<std::size_t>(i);
    if (j < s.id_validation_rms_torque.size()) {
      caption += " " + joint_label(p, i) + " " + num(s.id_validation_rms_torque[j], 3);
      if (j < s.id_nominal_validation_rms_torque.size())
        caption += " (" + num(s.id_nominal_validation_rms_torque[j], 3) + ")";
      caption += ";";
    }
  }
  b << "unset multiplot\n";
  caption.back() = '.';
  return {render_report_figure(dir, "identification_validation_torque", "Validation torque", caption, b.str(), 1100,
                               200 * n + 80)};
}

std::vector<Figure> plot_identification(const ChainPipelineSummary& s, const std::string& dir) {
  if (s.id_parameters.empty()) return {};
  if (s.id_from_log) return plot_log_identification(s, dir);
  const std::string data = report_data_file(dir, "identification_parameters");
  int within = 0, well = 0;
  double worst = -1.0;
  std::string worst_name;
  write_file_atomically(data, [&](std::ostream& out) {
    out << "# index |relative error| poorly_excited\n";
    for (std::size_t i = 0; i < s.id_parameters.size(); ++i) {
      const ChainBaseParameter& b = s.id_parameters[i];
      const double e = std::max(std::abs(b.relative_error), 1e-16);  // a log axis shows an exact estimate at 1e-16
      out << i + 1 << " " << e << " " << (b.poorly_excited ? 1 : 0) << "\n";
      if (b.poorly_excited) continue;
      ++well;
      within += std::abs(b.relative_error) <= 0.01 ? 1 : 0;
      if (std::abs(b.relative_error) > worst) worst = std::abs(b.relative_error), worst_name = b.name;
    }
  });
  std::ostringstream b;
  b << "set title 'Identified base parameters: relative error against the plant'\n"
    << "set xlabel 'base parameter (index in the table)'\nset ylabel '|estimate - truth| / |truth|'\n"
    << "set logscale y\nset format y '%.0e'\nset key top left\nset xrange [0:" << s.id_parameters.size() + 1 << "]\n"
    << "plot " << q(data) << " using 1:($3 == 0 ? $2 : 1/0) with impulses lw 3 lc rgb '#1f77b4' title 'well excited', "
    << q(data) << " using 1:($3 == 1 ? $2 : 1/0) with impulses lw 3 lc rgb '#bbbbbb' title 'poorly excited'\n";
  std::string caption = "Relative error of each of the " + std::to_string(s.id_parameters.size()) +
                        " identified base parameters (a zero truth: the absolute error). " + std::to_string(within) +
                        " of the " + std::to_string(well) + " well-excited ones are within 1 %";
  if (well > 0) caption += "; the largest error among them is " + num(worst, 3) + ", on " + worst_name;
  const std::size_t poor = s.id_parameters.size() - static_cast<std::size_t>(well);
  caption += poor == 0 ? "; every parameter is well excited." : "; " + std::to_string(poor) + " are poorly excited.";
  return {render_report_figure(dir, "identification_parameters", "Identified base parameters", caption, b.str(), 1100)};
}

std::vector<Figure> plot_tuning(const Problem& p, const ChainPipelineSummary& s, const std::string& dir) {
  const std::string history = join_path(dir, "history.csv");
  if (!s.tuned || !has_file(history)) return {};
  const auto c = csv_columns(history);
  // Where the best cost was found.
  int best_at = 0;
  {
    std::ifstream in(history);
    std::string line;
    std::getline(in, line);
    double best = INFINITY;
    while (std::getline(in, line)) {
      std::stringstream r(line);
      std::string cell;
      std::vector<double> v;
      while (std::getline(r, cell, ',')) v.push_back(std::strtod(cell.c_str(), nullptr));
      const std::size_t e = static_cast<std::size_t>(c.at("evaluation") - 1), k = static_cast<std::size_t>(c.at("cost") - 1);
      if (v.size() > std::max(e, k) && v[k] < best) best = v[k], best_at = static_cast<int>(v[e]);
    }
  }
  std::ostringstream b;
  b << "set datafile separator ','\nset title 'Gain tuning: cost of each evaluation and best so far'\n"
    << "set xlabel 'evaluation'\nset ylabel 'cost'\nset logscale y\nset format y '%.2e'\nset key top right\n"
    << "plot " << q(history) << " every ::1 using " << c.at("evaluation") << ":" << c.at("cost")
    << " with points pt 7 ps 0.6 lc rgb '#999999' title 'evaluation', " << q(history) << " every ::1 using "
    << c.at("evaluation") << ":" << c.at("best_cost") << " with steps lw 2 lc rgb '#d62728' title 'best so far'\n";
  std::string caption = s.tune_optimizer + " on the " + std::string(choice_name(s.tune_controller)) + " controller: cost " +
                        num(s.tune_baseline_cost) + " -> " + num(s.tune_tuned_cost) + " (" +
                        num(s.tune_tuned_cost / s.tune_baseline_cost, 3) + "x) in " +
                        std::to_string(s.tune_simulations) + " simulations";
  if (s.tune_scenarios > 1) caption += " (" + std::to_string(s.tune_scenarios) + " scenarios per evaluation)";
  caption += "; the best cost was found at evaluation " + std::to_string(best_at) + ".";
  // Whether the optimum is interior: a tuned gain within 0.1 % of a bound of its box.
  std::vector<FreeParameter> box;
  try {
    box = expand_free_gains(p.tuning.free.empty() ? default_chain_free_gains(s.tune_controller) : p.tuning.free,
                            static_cast<int>(joints_of(p).size()));
  } catch (const Error&) {
  }
  std::string at_bound;
  for (std::size_t k = 0; k < s.tune_gain_names.size() && k < s.tune_gains.size(); ++k)
    for (const FreeParameter& f : box)
      if (f.name == s.tune_gain_names[k]) {
        const double g = s.tune_gains[k];
        if (std::abs(g - f.lower) <= 1e-3 * std::max(std::abs(f.lower), 1e-12))
          at_bound += (at_bound.empty() ? "" : ", ") + f.name + " at its lower bound " + num(f.lower);
        if (std::abs(g - f.upper) <= 1e-3 * std::abs(f.upper))
          at_bound += (at_bound.empty() ? "" : ", ") + f.name + " at its upper bound " + num(f.upper);
      }
  // A minimum only when the optimizer says it converged; a run stopped by its budget or
  // interrupted found its best point so far.
  const bool converged = tuning_converged(s.tune_status);
  if (!box.empty() && !at_bound.empty())
    caption += " On the box's boundary: " + at_bound + " (a wider box may find less).";
  else if (!box.empty())
    caption += converged ? " Every tuned gain lies inside its bounds: the optimizer converged to a minimum inside the box."
                         : " No tuned gain is on a bound of its box; the optimizer stopped (" + std::string(choice_name(s.tune_status)) +
                               (s.tune_message.empty() ? "" : ": " + s.tune_message) +
                               ") before converging.";
  return {render_report_figure(dir, "tuning_convergence", "Tuning convergence", caption, b.str())};
}

}  // namespace

std::vector<Figure> plot_chain_run(const Problem& problem, const ChainPipelineSummary& summary,
                                   const std::string& dir) {
  if (!problem.robot.file) throw Error(problem.source + ": plot_chain_run needs a problem whose robot is a file");
  std::vector<Figure> figs;
  auto add = [&](std::vector<Figure> f) { figs.insert(figs.end(), f.begin(), f.end()); };
  add(plot_path(problem, summary, dir));
  add(plot_clik(problem, summary, dir));
  add(plot_control(problem, summary, dir));
  add(plot_identification(summary, dir));
  add(plot_validation_torque(problem, summary, dir));
  add(plot_tuning(problem, summary, dir));
  return figs;
}

ChainReportResult write_chain_report(const Problem& problem, const std::string& dir,
                                     const std::function<void(const std::string&)>& progress) {
  using namespace report_html;
  ensure_directory(dir);
  ChainPipelineIo io;
  io.stage = [&](const std::string& name) { return join_path(dir, name); };
  io.progress = progress;
  ChainReportResult r;
  r.summary = run_chain_pipeline(problem, io);
  if (progress) progress("rendering the figures");
  r.figures = plot_chain_run(problem, r.summary, dir);
  const ChainPipelineSummary& s = r.summary;
  const auto& joints = joints_of(problem);
  std::ostringstream h;
  h << head(problem.name, problem.source);
  h << "<p>Robot: " << escape(s.robot) << ", " << s.dof << " joints, task " << task_kind_name(s.task) << ".</p>\n";
  h << "<h2>Trajectory and CLIK</h2>\n<table>\n"
    << row({"arrival time [s]", "CLIK max position error [m]", "CLIK max orientation error [rad]",
            "min joint-limit margin", "without the null-space motion"}, true)
    << row({num(s.arrival_time), s.has_clik ? num(s.clik_max_position_error) : "",
            s.has_clik ? num(s.clik_max_orientation_error) : "", s.has_clik ? num(s.min_joint_limit_margin) : "",
            s.has_clik ? num(s.min_joint_limit_margin_without_null_space) : ""})
    << "</table>\n";
  if (!s.cases.empty()) {
    std::vector<std::string> head_row{"case", "status", "cost", "max position error [m]", "max orientation error [rad]"};
    for (std::size_t i = 0; i < joints.size(); ++i) head_row.push_back("max |q̃" + std::to_string(i + 1) + "|");
    h << "<h2>Control</h2>\n<table>\n" << row(head_row, true);
    for (const ChainCaseSummary& k : s.cases) {
      std::vector<std::string> cells{escape(k.name), escape(k.status), num(k.cost), num(k.max_position_error),
                                     num(k.max_orientation_error)};
      for (double e : k.max_abs_joint_error) cells.push_back(num(e, 3));
      h << row(cells);
    }
    h << "</table>\n";
  }
  if (!s.id_parameters.empty()) {
    h << "<h2>Identification</h2>\n<p>" << s.id_samples << " samples, " << s.id_base_parameters
      << " base parameters, condition number " << num(s.id_condition_number) << ".</p>\n<table>\n"
      << row({"#", "base parameter", "estimate", "std dev", "truth", "relative error", "poorly excited"}, true);
    for (std::size_t i = 0; i < s.id_parameters.size(); ++i) {
      const ChainBaseParameter& b = s.id_parameters[i];
      h << row({std::to_string(i + 1), escape(b.name), num(b.estimate, 6), num(b.std_dev, 3), num(b.truth, 6),
                num(b.relative_error, 3), b.poorly_excited ? "yes" : ""});
    }
    h << "</table>\n<table>\n" << row({"controller", "cost identified", "cost nominal", "cost exact"}, true);
    for (const ChainClosedLoop& c : s.closed_loop)
      h << row({escape(c.controller), num(c.identified), num(c.nominal), num(c.exact)});
    h << "</table>\n";
  }
  if (s.tuned) {
    h << "<h2>Tuning</h2>\n<table>\n"
      << row({"optimizer", "controller", "status", "baseline cost", "tuned cost", "simulations", "wall time [s]"}, true)
      << row({escape(s.tune_optimizer), escape(choice_name(s.tune_controller)), escape(choice_name(s.tune_status) + (s.tune_message.empty() ? std::string() : ": " + s.tune_message)), num(s.tune_baseline_cost),
              num(s.tune_tuned_cost), std::to_string(s.tune_simulations), num(s.tune_wall_time_s, 3)})
      << "</table>\n<table>\n" << row({"gain", "tuned value"}, true);
    for (std::size_t k = 0; k < s.tune_gain_names.size(); ++k)
      h << row({escape(s.tune_gain_names[k]), num(s.tune_gains[k], 6)});
    h << "</table>\n";
  }
  h << figures_and_tail(r.figures);
  r.index = join_path(dir, "index.html");
  write_file_atomically(r.index, [&](std::ostream& out) { out << h.str(); });
  return r;
}

}  // namespace robotune
