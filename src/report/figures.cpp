#include "robotune/report/figures.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "robotune/io/atomic_file.hpp"
#include "robotune/io/gnuplot.hpp"

namespace robotune {
namespace {

const char* kJointNames[4] = {"θ1 [rad]", "θ2 [rad]", "d3 [m]", "θ4 [rad]"};
const char* kErrorUnits[4] = {"[rad]", "[rad]", "[m]", "[rad]"};
const char* kTaskNames[4] = {"px [m]", "py [m]", "pz [m]", "φ [rad]"};
const char* kTorqueNames[4] = {"τ1 [N m]", "τ2 [N m]", "f3 [N]", "τ4 [N m]"};

// Common preamble: no enhanced text (names have underscores), a light grid.
const char* kPreamble = "set termoption noenhanced\nset grid\nset key font ',9'\n";


std::string q(const std::string& s) { return gnuplot_quote(s); }

std::string number(double v, int digits = 3) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

// Captions state what this run's data show, computed from them, never a fixed finding.
std::string path_caption(const PlanReport& plan) {
  std::string c = "The trapezoidal via-point path in operational space with its waypoints.";
  if (plan.closest.size() < 3) return c;
  double widest = 0.0;
  std::string list;
  for (std::size_t j = 1; j + 1 < plan.closest.size(); ++j) {
    widest = std::max(widest, plan.closest[j].distance);
    list += (list.empty() ? "" : ", ") + number(plan.closest[j].distance);
  }
  if (widest < 1e-9) return c + " It passes through every intermediate waypoint.";
  return c + " Closest approach to the intermediate waypoints: " + list + " m (the anticipation " +
         "makes the path pass near, not through, those with a non-zero distance).";
}

std::string clik_error_caption(const ClikResult<4>& clik) {
  Vector<double, 4> peak = Vector<double, 4>::Zero();
  for (const auto& s : clik.samples) peak = peak.cwiseMax(s.e.cwiseAbs());
  std::string c = "Operational-space error of the CLIK along the path: peak |e| = [";
  for (int i = 0; i < 4; ++i) c += (i ? ", " : "") + number(peak(i));
  c += "] (m, m, m, rad)";
  if (!clik.finite) c += "; the run became non-finite and stopped";
  return c + ".";
}

std::string control_error_caption(const std::vector<SeedCase>& cases) {
  std::string c = "Joint position errors q_d − q of each case; peak |q̃| and the joint where it "
                  "is largest:";
  for (const SeedCase& k : cases) {
    const auto& e = k.result.metrics.max_abs_joint_error;
    int worst = 0;
    e.maxCoeff(&worst);
    c += " " + k.name + " " + number(e.maxCoeff()) +
         (e.maxCoeff() > 0 ? " (joint " + std::to_string(worst + 1) + ")" : "") + ";";
    if (!k.result.ok()) c += " (" + k.result.brief_report() + ")";
  }
  c.back() = '.';
  return c;
}

std::string torque_caption(const std::vector<SeedCase>& cases) {
  std::string c = "Applied joint torques and force of each case; time at a torque limit (τmax):";
  for (const SeedCase& k : cases)
    c += " " + k.name + " " + number(k.result.metrics.saturation_time) + " s;";
  c.back() = '.';
  return c;
}

}  // namespace

std::string report_data_file(const std::string& dir, const std::string& name) {
  const std::string d = join_path(dir, "data");
  ensure_directory(d);
  return join_path(d, name + ".dat");
}

Figure render_report_figure(const std::string& dir, const std::string& name, const std::string& title,
                            const std::string& caption, const std::string& body, int w, int h) {
  Figure f{name, title, caption, {}};
  f.files = render_figure(dir, name, std::string(kPreamble) + body, w, h);
  return f;
}

std::vector<std::string> figure_files(const std::vector<Figure>& figures) {
  std::vector<std::string> out;
  for (const Figure& f : figures) out.insert(out.end(), f.files.begin(), f.files.end());
  return out;
}

std::vector<Figure> plot_plan(const std::string& dir, const PlanReport& plan) {
  const std::string path = report_data_file(dir, "plan");
  write_file_atomically(path, [&](std::ostream& out) {
    out << "# t px py pz phi vx vy vz vphi ax ay az aphi\n";
    for (std::size_t k = 0; k < plan.samples.size(); ++k) {
      const auto& s = plan.samples[k];
      out << plan.times[k];
      for (int i = 0; i < 4; ++i) out << " " << s.position(i);
      for (int i = 0; i < 4; ++i) out << " " << s.velocity(i);
      for (int i = 0; i < 4; ++i) out << " " << s.acceleration(i);
      out << "\n";
    }
  });
  const std::string wp = report_data_file(dir, "waypoints");
  write_file_atomically(wp, [&](std::ostream& out) {
    out << "# px py pz index\n";
    for (std::size_t j = 0; j < plan.waypoints.size(); ++j)
      out << plan.waypoints[j](0) << " " << plan.waypoints[j](1) << " " << plan.waypoints[j](2)
          << " " << j << "\n";
  });
  std::vector<Figure> figs;
  std::ostringstream b3;
  b3 << "set title 'Operational-space path and its waypoints'\n"
     << "set xlabel 'px [m]'\nset ylabel 'py [m]'\nset zlabel 'pz [m]' rotate parallel\n"
     << "set view 60,35\nset ticslevel 0\nset key top left\n"
     << "splot " << q(path) << " using 2:3:4 with lines lw 2 title 'path',"
     << q(wp) << " using 1:2:3 with points pt 7 ps 1.5 title 'waypoints',"
     << q(wp) << " using 1:2:3:(sprintf('p%d', $4)) with labels offset 1.5,1 notitle\n";
  figs.push_back(render_report_figure(dir, "path_3d", "3-D path", path_caption(plan), b3.str()));
  std::ostringstream bp;
  bp << "set title 'Position along each axis'\nset xlabel 't [s]'\nset ylabel 'position [m], φ [rad]'\n"
     << "set arrow from " << plan.arrival_time << ", graph 0 to " << plan.arrival_time
     << ", graph 1 nohead dt 2\n"
     << "plot " << q(path) << " using 1:2 with lines lw 2 title 'px [m]', '' using 1:3 with lines lw 2 "
     << "title 'py [m]', '' using 1:4 with lines lw 2 title 'pz [m]', '' using 1:5 with lines lw 2 "
     << "title 'φ [rad]'\n";
  figs.push_back(render_report_figure(dir, "path_position", "Position along each axis",
                        "px, py, pz and φ of the planned path against time; the dashed line marks "
                        "the arrival at the last waypoint.",
                        bp.str()));
  std::ostringstream bv;
  bv << "set title 'Velocity along each axis'\nset xlabel 't [s]'\nset ylabel 'velocity [m/s], [rad/s]'\n"
     << "plot " << q(path) << " using 1:6 with lines lw 2 title 'vx [m/s]', '' using 1:7 with lines lw 2 "
     << "title 'vy [m/s]', '' using 1:8 with lines lw 2 title 'vz [m/s]', '' using 1:9 with lines lw 2 "
     << "title 'vφ [rad/s]'\n";
  figs.push_back(render_report_figure(dir, "path_velocity", "Velocity along each axis",
                        "Velocities of the planned path: trapezoids per segment, overlapping "
                        "during each anticipation.",
                        bv.str()));
  return figs;
}

std::vector<Figure> plot_clik(const std::string& dir, const ClikResult<4>& clik) {
  const std::string path = report_data_file(dir, "clik");
  write_file_atomically(path, [&](std::ostream& out) {
    out << "# t q1..4 e1..4\n";
    for (const auto& s : clik.samples) {
      out << s.t;
      for (int i = 0; i < 4; ++i) out << " " << s.q(i);
      for (int i = 0; i < 4; ++i) out << " " << s.e(i);
      out << "\n";
    }
  });
  std::vector<Figure> figs;
  std::ostringstream bq;
  bq << "set multiplot layout 2,2 title 'CLIK joint variables'\nset xlabel 't [s]'\n";
  for (int i = 0; i < 4; ++i)
    bq << "set ylabel " << q(kJointNames[i]) << "\nplot " << q(path) << " using 1:" << 2 + i
       << " with lines lw 2 title " << q(std::string("q") + std::to_string(i + 1)) << "\n";
  bq << "unset multiplot\n";
  figs.push_back(render_report_figure(dir, "clik_joints", "CLIK joint variables",
                        "Joint variables from the second-order CLIK along the path (the "
                        "controllers' setpoints).",
                        bq.str()));
  std::ostringstream be;
  be << "set multiplot layout 2,2 title 'CLIK operational-space errors e = x_d - k(q)'\n"
     << "set xlabel 't [s]'\nset format y '%.1e'\n";
  for (int i = 0; i < 4; ++i)
    be << "set ylabel " << q(std::string("e") + std::to_string(i + 1) + " " + kErrorUnits[i])
       << "\nplot " << q(path) << " using 1:" << 6 + i << " with lines lw 2 title "
       << q(std::string("error in ") + kTaskNames[i]) << "\n";
  be << "unset multiplot\n";
  figs.push_back(render_report_figure(dir, "clik_errors", "CLIK operational-space errors",
                        clik_error_caption(clik), be.str()));
  return figs;
}

std::vector<Figure> plot_control(const std::string& dir, const std::vector<SeedCase>& cases) {
  std::vector<std::string> files;
  for (const SeedCase& c : cases) {
    const std::string path = report_data_file(dir, "control_" + c.name);
    write_file_atomically(path, [&](std::ostream& out) {
      out << "# t e1..4 edot1..4 tau1..4\n";
      for (const auto& r : c.result.log) {
        out << r.t;
        for (int i = 0; i < 4; ++i) out << " " << r.e(i);
        for (int i = 0; i < 4; ++i) out << " " << r.ed(i);
        for (int i = 0; i < 4; ++i) out << " " << r.tau(i);
        out << "\n";
      }
    });
    files.push_back(path);
  }
  auto panels = [&](const std::string& title, int column0, const char* const* ylabels,
                    const std::string& prefix) {
    std::ostringstream b;
    b << "set multiplot layout 2,2 title " << q(title) << "\nset xlabel 't [s]'\n";
    for (int i = 0; i < 4; ++i) {
      b << "set ylabel " << q(prefix + std::to_string(i + 1) + " " + ylabels[i]) << "\nplot ";
      for (std::size_t c = 0; c < cases.size(); ++c)
        b << (c ? ", " : "") << q(files[c]) << " using 1:" << column0 + i
          << " with lines lw 1.5 title " << q(cases[c].name);
      b << "\n";
    }
    b << "unset multiplot\n";
    return b.str();
  };
  const char* vel_units[4] = {"[rad/s]", "[rad/s]", "[m/s]", "[rad/s]"};
  const char* torque_units[4] = {"[N m]", "[N m]", "[N]", "[N m]"};
  std::vector<Figure> figs;
  figs.push_back(render_report_figure(dir, "control_position_errors", "Joint position errors",
                        control_error_caption(cases),
                        panels("Joint position errors q_d - q", 2, kErrorUnits, "e"), 1100, 700));
  figs.push_back(render_report_figure(dir, "control_velocity_errors", "Joint velocity errors",
                        "Joint velocity errors of the same cases.",
                        panels("Joint velocity errors", 6, vel_units, "edot"), 1100, 700));
  figs.push_back(render_report_figure(dir, "control_torques", "Joint torques",
                        torque_caption(cases),
                        panels("Applied torques", 10, torque_units, "tau"), 1100, 700));
  return figs;
}

std::vector<Figure> plot_identification(const std::string& dir, const IdentificationReport& id,
                                        const IdentificationData& validation) {
  const std::string path = report_data_file(dir, "identification_torque");
  write_file_atomically(path, [&](std::ostream& out) {
    out << "# t measured1..4 predicted1..4\n";
    for (std::size_t k = 0; k < validation.size(); ++k) {
      const Vector<double, 4> pred =
          id.model.regressor(validation.q[k], validation.qd[k], validation.qdd[k]) * id.estimate.pi;
      out << validation.t[k];
      for (int i = 0; i < 4; ++i) out << " " << validation.tau[k](i);
      for (int i = 0; i < 4; ++i) out << " " << pred(i);
      out << "\n";
    }
  });
  std::vector<Figure> figs;
  std::ostringstream bt;
  bt << "set multiplot layout 2,2 title 'Validation trajectory: measured and predicted torque'\n"
     << "set xlabel 't [s]'\n";
  for (int i = 0; i < 4; ++i)
    bt << "set ylabel " << q(kTorqueNames[i]) << "\nplot " << q(path) << " using 1:" << 2 + i
       << " with lines lw 1 lc rgb '#999999' title 'measured', '' using 1:" << 6 + i
       << " with lines lw 1.5 lc rgb '#d62728' title 'predicted Y π̂'\n";
  bt << "unset multiplot\n";
  figs.push_back(render_report_figure(dir, "identification_torque", "Measured and predicted torque",
                        "Torque measured on a validation trajectory not used for fitting, and the "
                        "torque the identified model predicts from the same (filtered) motion.",
                        bt.str(), 1100, 700));
  const std::string pp = report_data_file(dir, "identification_parameters");
  const bool truth = id.generated;
  write_file_atomically(pp, [&](std::ostream& out) {
    out << "# index name estimate/ref std/ref truth/ref\n";
    for (int i = 0; i < ScaraModel<double>::kNumBaseParameters; ++i) {
      const double ref = truth && id.truth(i) != 0 ? id.truth(i) : std::abs(id.estimate.pi(i)) + 1e-300;
      out << i << " " << ScaraModel<double>::kBaseParameterNames[i] << " "
          << id.estimate.pi(i) / ref << " " << id.estimate.std_dev(i) / std::abs(ref) << " "
          << (truth ? id.truth(i) / ref : 1.0) << "\n";
    }
  });
  std::ostringstream bp;
  bp << "set title 'Estimated base parameters (±1 std dev) relative to the truth'\n"
     << "set ylabel 'estimate / truth'\nset xlabel 'base parameter'\n"
     << "set xtics rotate by -45 font ',8'\nset xrange [-0.7:12.7]\nset yrange [0.9:1.1]\n"
     << "set key top right\n"
     << "plot " << q(pp) << " using 1:5:xtic(2) with points pt 5 ps 1.2 lc rgb '#2ca02c' title 'truth', "
     << "'' using 1:3:4 with yerrorbars pt 7 ps 1 lc rgb '#1f77b4' title 'estimate ± std dev'\n";
  std::string caption = truth ? "Each base parameter's estimate with its standard deviation, "
                                "relative to the truth (1)."
                              : "Each base parameter's estimate with its standard deviation, "
                                "relative to the estimate (the truth of a log is unknown).";
  std::string outside, poor;
  for (int i = 0; i < ScaraModel<double>::kNumBaseParameters; ++i) {
    const double ref = truth && id.truth(i) != 0 ? id.truth(i) : std::abs(id.estimate.pi(i)) + 1e-300;
    if (std::abs(id.estimate.pi(i) / ref - 1.0) > 0.1)
      outside += std::string(outside.empty() ? "" : ", ") + ScaraModel<double>::kBaseParameterNames[i];
  }
  for (int i : id.estimate.poorly_excited)
    poor += std::string(poor.empty() ? "" : ", ") + ScaraModel<double>::kBaseParameterNames[i];
  if (!outside.empty()) caption += " Outside the ±10 % window: " + outside + ".";
  caption += poor.empty() ? " Every parameter is well excited (std dev ≤ 10 % of its value)."
                          : " Poorly excited (std dev > 10 % of the value): " + poor + ".";
  figs.push_back(render_report_figure(dir, "identification_parameters", "Estimated parameters", caption,
                        bp.str()));
  return figs;
}

std::vector<Figure> plot_tuning(const std::string& dir, const std::vector<TuningResult>& runs) {
  double lo = INFINITY, hi = 0;
  for (const TuningResult& r : runs)
    for (const HistoryEntry& h : r.history) {
      lo = std::min(lo, h.best_cost);
      hi = std::max(hi, h.best_cost);
    }
  std::ostringstream b;
  b << "set title 'Gain tuning: best cost so far'\nset xlabel 'simulations'\n"
    << "set ylabel 'best cost'\nset logscale y\nset logscale x\nset key top right\n"
    << "set format y '%.2e'\n";
  if (hi > lo && lo > 0) b << "set yrange [" << 0.95 * lo << ":" << 1.05 * hi << "]\n";
  b << "plot ";
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const std::string path = report_data_file(dir, "tuning_" + runs[r].optimizer);
    write_file_atomically(path, [&](std::ostream& out) {
      out << "# simulation cost best_cost\n";
      for (const HistoryEntry& h : runs[r].history)
        out << h.evaluation << " " << h.cost << " " << h.best_cost << "\n";
    });
    b << (r ? ", " : "") << q(path) << " using 1:3 with steps lw 2" << gnuplot_line_style(static_cast<int>(r))
      << " title " << q(runs[r].optimizer);
  }
  b << "\n";
  return {render_report_figure(dir, "tuning_convergence", "Tuning convergence",
                 "Best cost found against the simulations used, for each optimizer (gradient "
                 "evaluations count as simulations).",
                 b.str())};
}

std::vector<Figure> plot_sweeps(const std::string& dir, const std::vector<CostSweep>& sweeps) {
  const int n = static_cast<int>(sweeps.size());
  const int cols = n > 4 ? 4 : n, rows = (n + cols - 1) / cols;
  std::ostringstream b;
  b << "set multiplot layout " << rows << "," << cols << " title '1-D cost sweeps through the "
    << "optimum (cost relative to the optimum)'\nset logscale x\nset yrange [0.99:1.5]\n"
    << "unset key\n";
  for (const CostSweep& s : sweeps) {
    const std::string path = report_data_file(dir, "sweep_" + s.gain);
    write_file_atomically(path, [&](std::ostream& out) {
      out << "# value cost\n";
      for (std::size_t k = 0; k < s.values.size(); ++k)
        out << s.values[k] << " " << s.costs[k] / s.optimum_cost << "\n";
    });
    b << "set title " << q(s.gain) << "\nset xlabel " << q(s.gain + " (gain units)")
      << "\nset ylabel 'cost / optimum'\n"
      << "plot " << q(path) << " using 1:2 with linespoints pt 7 ps 0.5 lw 1.5, '-' using 1:2 "
      << "with points pt 7 ps 1.5 lc rgb '#d62728'\n"
      << s.optimum << " 1\ne\n";
  }
  b << "unset multiplot\n";
  std::string caption = "The tuning cost, relative to its optimum, along each free gain through "
                        "the tuned optimum (red), the others held; the x range is the gain's "
                        "bounds.";
  std::string lower_than_optimum, flat;
  for (const CostSweep& s : sweeps) {
    if (s.costs.empty() || !(s.optimum_cost > 0)) continue;
    const double lo = *std::min_element(s.costs.begin(), s.costs.end());
    const double hi = *std::max_element(s.costs.begin(), s.costs.end());
    if (lo < s.optimum_cost * (1 - 1e-9))
      lower_than_optimum += (lower_than_optimum.empty() ? "" : ", ") + s.gain;
    if (hi < s.optimum_cost * 1.01) flat += (flat.empty() ? "" : ", ") + s.gain;
  }
  caption += lower_than_optimum.empty()
                 ? " No sweep finds a lower cost than the optimum."
                 : " Lower costs than the optimum along: " + lower_than_optimum +
                       " (the optimizer stopped short there).";
  if (!flat.empty()) caption += " Within 1 % over the whole range: " + flat + ".";
  return {render_report_figure(dir, "tuning_sweeps", "1-D cost sweeps", caption, b.str(), 1400, 330 * rows)};
}

}  // namespace robotune
