// Recorded logs of any chain (issue 14, items 4 and 5): the derivative estimators against
// analytic sinusoids and polynomials, the column mapping and units against the SI values
// they stand for, gaps and jitter, the errors of bad logs, and identification from a log
// of the UR5 plant (friction, payload, encoder and torque noise) whose q̇ and q̈ come from
// the filter alone: held-out validation at the torque noise, the same model from a log
// with other column names, degrees, milliseconds and a 5 ms gap.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "robotune/error.hpp"
#include "robotune/identification/chain_identification.hpp"
#include "robotune/identification/joint_log.hpp"
#include "robotune/model/serial_chain.hpp"
#include "robotune/problem/load_problem.hpp"
#include "robotune/robot/dh_loader.hpp"
#include "support/dh_drives.hpp"
#include "support/nominal_rms.hpp"

namespace robotune {
namespace {

using Ur5 = SerialChain<double, 6>;

// Two joints: q1 = 0.5 sin(ω t) + 0.2 cos(3 ω t + 0.3), q2 = 0.3 sin(2 ω t), ω = π rad/s
// (0.5 Hz), at 1 kHz for 4 s.
struct Sinusoids {
  static constexpr double w = kPi;
  static double q(int i, double t) { return i == 0 ? 0.5 * std::sin(w * t) + 0.2 * std::cos(3 * w * t + 0.3) : 0.3 * std::sin(2 * w * t); }
  static double qd(int i, double t) {
    return i == 0 ? 0.5 * w * std::cos(w * t) - 0.6 * w * std::sin(3 * w * t + 0.3) : 0.6 * w * std::cos(2 * w * t);
  }
  static double qdd(int i, double t) {
    return i == 0 ? -0.5 * w * w * std::sin(w * t) - 1.8 * w * w * std::cos(3 * w * t + 0.3)
                  : -1.2 * w * w * std::sin(2 * w * t);
  }
};

JointLogSegment sinusoid_segment(double noise, bool with_velocity) {
  JointLogSegment s;
  s.t0 = 0.0;
  s.step = 1e-3;
  const int n = 4000;
  s.q.resize(n, 2);
  s.tau.setZero(n, 2);
  if (with_velocity) s.qd.resize(n, 2);
  std::mt19937 rng(3);
  std::normal_distribution<double> e(0.0, noise > 0 ? noise : 1.0);
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < 2; ++i) {
      s.q(k, i) = Sinusoids::q(i, k * s.step) + (noise > 0 ? e(rng) : 0.0);
      if (with_velocity) s.qd(k, i) = Sinusoids::qd(i, k * s.step);
    }
  return s;
}

// The largest error of q, q̇, q̈ over the kept samples, relative to each signal's peak (1 for
// q̈ ≈ 18 rad/s²).
Eigen::Vector3d errors(const DifferentiatedSegment& d) {
  Eigen::Vector3d e = Eigen::Vector3d::Zero(), peak = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < d.size(); ++k)
    for (int i = 0; i < 2; ++i) {
      const Eigen::Index r = static_cast<Eigen::Index>(k);
      const double t = d.t[k];
      e(0) = std::max(e(0), std::abs(d.q(r, i) - Sinusoids::q(i, t)));
      e(1) = std::max(e(1), std::abs(d.qd(r, i) - Sinusoids::qd(i, t)));
      e(2) = std::max(e(2), std::abs(d.qdd(r, i) - Sinusoids::qdd(i, t)));
      peak = peak.cwiseMax(Eigen::Vector3d(std::abs(Sinusoids::q(i, t)), std::abs(Sinusoids::qd(i, t)),
                                           std::abs(Sinusoids::qdd(i, t))));
    }
  return e.cwiseQuotient(peak);
}

// Noise-free: the zero-phase filter at 20 Hz passes 1.5 Hz with gain 1 − (1.5/20)⁴ = 1 − 3e-5
// and the central differences err by h² q⁽⁴⁾/12: q̈ within 1e-4 of its peak (observed
// below); Savitzky–Golay (degree 4, window 83 samples at 20 Hz) within 1e-3 (its error on
// a sinusoid grows as (ω m h)⁴). With encoder noise σ = 1e-6 rad both stay within 2e-3 on
// q̈ — the noise amplified by 1/h² = 1e6 without a filter would be 100 % of the peak (the
// filter's dropped ends excluded). From a logged q̇ the filter's q̈ is one difference of q̇.
TEST(LogDerivatives, FilterAndSavitzkyGolayAgainstAnalyticSinusoids) {
  for (const DerivativeMethod m : {DerivativeMethod::kFilter, DerivativeMethod::kSavitzkyGolay}) {
    const DifferentiatedSegment clean = differentiate(sinusoid_segment(0.0, false), m, 20.0);
    ASSERT_GT(clean.size(), 3000u);
    const Eigen::Vector3d e = errors(clean);
    const double tol = m == DerivativeMethod::kFilter ? 1e-4 : 1e-3;
    EXPECT_LT(e(0), tol) << choice_name(m);
    EXPECT_LT(e(1), tol) << choice_name(m);
    EXPECT_LT(e(2), tol) << choice_name(m);
    const Eigen::Vector3d noisy = errors(differentiate(sinusoid_segment(1e-6, false), m, 20.0));
    EXPECT_LT(noisy(2), 2e-3) << choice_name(m);
    const Eigen::Vector3d logged = errors(differentiate(sinusoid_segment(0.0, true), m, 20.0));
    EXPECT_LT(logged(2), tol) << choice_name(m);
  }
  // The measured torque is kept as it is, never filtered.
  JointLogSegment s = sinusoid_segment(0.0, false);
  s.tau.col(0).setLinSpaced(-1.0, 1.0);
  const DifferentiatedSegment d = differentiate(s, DerivativeMethod::kFilter, 20.0);
  const Eigen::Index trim = static_cast<Eigen::Index>(derivative_trim(DerivativeMethod::kFilter, 1e-3, 20.0));
  EXPECT_EQ(d.tau(0, 0), s.tau(trim, 0));
}

// A degree-4 polynomial is what Savitzky–Golay fits: its value and both derivatives come
// back to round-off on any window; the trim is the half window.
TEST(LogDerivatives, SavitzkyGolayIsExactOnAQuarticPolynomial) {
  JointLogSegment s;
  s.step = 2e-3;
  s.t0 = -1.0;
  const int n = 600;
  s.q.resize(n, 1);
  s.tau.setZero(n, 1);
  auto p = [](double t) { return 0.3 - 0.5 * t + 0.7 * t * t - 0.2 * t * t * t + 0.9 * t * t * t * t; };
  auto pd = [](double t) { return -0.5 + 1.4 * t - 0.6 * t * t + 3.6 * t * t * t; };
  auto pdd = [](double t) { return 1.4 - 1.2 * t + 10.8 * t * t; };
  for (int k = 0; k < n; ++k) s.q(k, 0) = p(s.t0 + k * s.step);
  const DifferentiatedSegment d = differentiate(s, DerivativeMethod::kSavitzkyGolay, 10.0);
  EXPECT_EQ(d.size(), static_cast<std::size_t>(n) - 2 * derivative_trim(DerivativeMethod::kSavitzkyGolay, 2e-3, 10.0));
  double worst = 0.0;
  for (std::size_t k = 0; k < d.size(); ++k) {
    const double t = d.t[k];
    const Eigen::Index r = static_cast<Eigen::Index>(k);
    worst = std::max({worst, std::abs(d.q(r, 0) - p(t)), std::abs(d.qd(r, 0) - pd(t)), std::abs(d.qdd(r, 0) - pdd(t)) * 1e-3});
  }
  EXPECT_LT(worst, 1e-8);
  EXPECT_EQ(savitzky_golay_half_window(1e-3, 20.0), 41);  // ((4 + 1) / 0.04 + 4.6) / 3.2 = 40.5
}

std::string temp_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

// Columns by other names, t in ms, q in deg (revolute) and mm (prismatic), currents in A:
// the SI values they stand for. Bad logs name file, row, column and value.
TEST(JointLogFile, ColumnsAndUnitsGiveSiValuesAndBadLogsNameTheCell) {
  const std::string path = temp_file("units.csv",
                                     "time_ms,pos_a,pos_b,cur_a,cur_b\n"
                                     "0,90,10,1,2\n"
                                     "1,180,20,0.5,-1\n"
                                     "2,-45,-5,0,0\n");
  JointLogFormat f;
  f.columns = parse_log_columns("t=time_ms,q1=pos_a,q2=pos_b,tau1=cur_a,tau2=cur_b", 2);
  parse_log_units("t=ms,q=deg,d=mm,tau=A", f);
  f.torque_constants = {0.1, 0.2};
  f.gear_ratios = {100.0, 50.0};
  const JointLog log = load_joint_log(path, {false, true}, f);
  ASSERT_EQ(log.size(), 3u);
  EXPECT_DOUBLE_EQ(log.t[1], 1e-3);
  EXPECT_DOUBLE_EQ(log.q(1, 0), kPi);     // 180 deg
  EXPECT_DOUBLE_EQ(log.q(1, 1), 0.02);    // 20 mm
  EXPECT_DOUBLE_EQ(log.tau(0, 0), 10.0);  // 1 A · 0.1 N m/A · 100
  EXPECT_DOUBLE_EQ(log.tau(1, 1), -10.0);
  EXPECT_FALSE(log.has_velocity());
  EXPECT_EQ(log.rows[2], 4u);

  // The same map from a YAML file.
  const std::string map = temp_file("columns.yaml", "t: time_ms\nq1: pos_a\nq2: pos_b\ntau1: cur_a\ntau2: cur_b\n");
  EXPECT_EQ(parse_log_columns(map, 2), f.columns);

  const std::string nan = temp_file("nan.csv", "t,q1,tau1\n0,0,0\n0.001,nan,0\n");
  EXPECT_NE(error_of([&] { load_joint_log(nan, {false}, JointLogFormat{}); }).find(":3: column 'q1' = 'nan'"),
            std::string::npos);
  const std::string back = temp_file("back.csv", "t,q1,tau1\n0,0,0\n0.002,0,0\n0.001,0,0\n");
  EXPECT_NE(error_of([&] { load_joint_log(back, {false}, JointLogFormat{}); })
                .find(":4: column 't' = 0.001: time must increase (row 3 before it has 0.002)"),
            std::string::npos);
  // The earlier time as the log writes it (robotune's own logs write 17 digits), not rounded
  // to 6 (it said "= 4.9989999999999997: ... has 4.999").
  const std::string same = temp_file("same.csv", "t,q1,tau1\n0,0,0\n4.9989999999999997,0,0\n4.9989999999999997,0,0\n");
  EXPECT_NE(error_of([&] { load_joint_log(same, {false}, JointLogFormat{}); })
                .find(":4: column 't' = 4.9989999999999997: time must increase (row 3 before it has 4.9989999999999997)"),
            std::string::npos);
  // A hexadecimal float, which strtod reads, is a corrupt cell.
  const std::string hex = temp_file("hex.csv", "t,q1,tau1\n0,0,0\n0.001,0x1p-3,0\n");
  EXPECT_NE(error_of([&] { load_joint_log(hex, {false}, JointLogFormat{}); })
                .find(":3: column 'q1' = '0x1p-3': expected a finite number"),
            std::string::npos);
  const std::string missing = error_of([&] { load_joint_log(path, {false, true}, JointLogFormat{}); });
  EXPECT_NE(missing.find(":1: no column 't' for t"), std::string::npos) << missing;
  EXPECT_NE(missing.find("--columns t=NAME"), std::string::npos) << missing;
  EXPECT_NE(error_of([&] { parse_log_columns("q3=x", 2); }).find("'q3' is not a log key"), std::string::npos);
  EXPECT_NE(error_of([&] { parse_log_columns("q1=x,q2=x", 2); }).find("column 'x' is given for both"), std::string::npos);
  JointLogFormat g;
  EXPECT_NE(error_of([&] { parse_log_units("qd=deg", g); }).find("qd takes rad/s or deg/s"), std::string::npos);
  EXPECT_NE(error_of([&] { parse_log_units("t=min", g); }).find("t takes s, ms, us or ns"), std::string::npos);
  parse_log_units("t=us", g);
  EXPECT_EQ(g.time_scale, 1e-6);
  // The hint names each other unit that samples the log at 10 Hz to 100 kHz, bounds included:
  // a step of 10 read in s is 100 Hz in ms or 100 kHz in µs; 100 read in ms is 10 kHz in µs.
  EXPECT_EQ(time_unit_hint(10.0, 1.0),
            "if the time column is in milliseconds (a log at 100 Hz), give --units t=ms; or, if the time column is "
            "in microseconds (a log at 100000 Hz), give --units t=us");
  EXPECT_EQ(time_unit_hint(100.0, 1e-3), "if the time column is in microseconds (a log at 10000 Hz), give --units t=us");
  EXPECT_EQ(time_unit_hint(0.05, 1e-3), "if the time column is in seconds (a log at 20 Hz), leave t=ms out");
  EXPECT_EQ(time_unit_hint(1e-3, 1.0), "");
  parse_log_units("t=ns", g);
  EXPECT_EQ(g.time_scale, 1e-9);
  // A quantity given twice is ambiguous; d=mm on an arm without prismatic joints is a mistake.
  EXPECT_NE(error_of([&] { parse_log_units("q=deg, t=ms,q=rad", g); }).find("q is given twice ('q=deg' and 'q=rad')"),
            std::string::npos);
  JointLogFormat mm;
  mm.columns = f.columns;
  parse_log_units("t=ms,d=mm", mm);
  EXPECT_NE(error_of([&] { load_joint_log(path, {false, false}, mm); }).find("--units d=mm scales prismatic joints"),
            std::string::npos);
  EXPECT_NO_THROW(load_joint_log(path, {false, true}, mm));
  JointLogFormat amps;
  amps.columns = f.columns;
  parse_log_units("t=ms,tau=A", amps);
  EXPECT_NE(error_of([&] { load_joint_log(path, {false, true}, amps); }).find("torque constant"), std::string::npos);
}

// The spectrum's cutoff does not depend on the segment's length being FFT-friendly: 4097
// samples (17 · 241, padded to 4320 = 2^5 3^3 5) give the cutoff of 4096 = 2^12 to within a
// frequency bin (10 / (4320 · 1 ms) = 2.3 Hz of cutoff), for a Hann-windowed band of 3 to
// 12 Hz at 1 kHz (cutoff about 10 · 12 Hz).
TEST(LogDerivatives, TheSpectrumsCutoffIsTheSameOnAnAwkwardLength) {
  const auto segment = [](int n) {
    JointLogSegment s;
    s.step = 1e-3;
    s.q.resize(n, 2);
    const double T = 4.096;  // the same window for both lengths
    for (int k = 0; k < n; ++k) {
      const double t = k * 1e-3, w = std::pow(std::sin(kPi * std::min(t, T) / T), 2);
      s.q(k, 0) = w * (std::sin(2 * kPi * 3.0 * t) + 0.5 * std::sin(2 * kPi * 7.0 * t + 0.4));
      s.q(k, 1) = w * 0.3 * std::sin(2 * kPi * 12.0 * t + 1.1);
    }
    return s;
  };
  const double smooth = cutoff_from_spectrum(segment(4096)), awkward = cutoff_from_spectrum(segment(4097));
  EXPECT_GT(smooth, 100.0);
  EXPECT_LT(smooth, 160.0);
  EXPECT_NEAR(awkward, smooth, 2.5);
}

// A position that leaves its neighbours' line by more than an arm's motion puts there, with
// no time gap, is an input error naming the row and column: a one-row glitch (0.05 rad) and
// a step (4 mm on the prismatic joint) in a 1 kHz log of the two sinusoids (accelerations up
// to 23 rad/s^2) with 1e-5 encoder noise. A 0.5 mrad glitch (under the 1 mrad floor, at
// 1 kHz and at 10 kHz), fast smooth motion (450 rad/s^2) and a step across a time gap load.
TEST(JointLogFile, APositionJumpWithoutATimeGapIsAnErrorNamingTheRow) {
  std::mt19937 rng(3);
  std::normal_distribution<double> unit_noise(0.0, 1.0);
  const auto log_text = [&](double glitch_q1, double step_q2, bool fast, bool gap, double step = 1e-3,
                            double sigma = 1e-5) {
    std::ostringstream s;
    s << std::setprecision(17) << "t,q1,q2,tau1,tau2\n";
    const auto noise = [&](std::mt19937&) { return sigma * unit_noise(rng); };
    for (int k = 0; k < 2000; ++k) {
      const double t = k * step + (gap && k >= 1000 ? 0.01 : 0.0);
      double q1 = fast ? 0.5 * std::sin(30.0 * t) : Sinusoids::q(0, t), q2 = Sinusoids::q(1, t);
      if (k == 700) q1 += glitch_q1;
      if (k >= 1000) q2 += step_q2;
      s << t << "," << q1 + noise(rng) << "," << q2 + noise(rng) << ",0,0\n";
    }
    return s.str();
  };
  const std::vector<bool> prismatic{false, true};
  const std::string glitch = temp_file("glitch.csv", log_text(0.05, 0.0, false, false));
  const std::string e1 = error_of([&] { load_joint_log(glitch, prismatic, JointLogFormat{}); });
  // Data row 700 is line 702; the glitch is its whole size off, its neighbours half of it.
  EXPECT_NE(e1.find("glitch.csv:702: column 'q1': the position "), std::string::npos) << e1;
  EXPECT_NE(e1.find("rad off the line through rows 701 and 703"), std::string::npos) << e1;
  EXPECT_NE(e1.find("(limit: 1000,"), std::string::npos) << e1;
  const std::string step = temp_file("step.csv", log_text(0.0, 0.004, false, false));
  const std::string e2 = error_of([&] { load_joint_log(step, prismatic, JointLogFormat{}); });
  EXPECT_NE(e2.find("step.csv:1001: column 'q2': the position jumps from "), std::string::npos) << e2;
  EXPECT_NE(e2.find(" m to row 1002, 0.00"), std::string::npos) << e2;  // 0.004 and the noise
  EXPECT_NE(e2.find(" m beyond the motion around it"), std::string::npos) << e2;
  for (const auto& [name, text] : std::vector<std::pair<std::string, std::string>>{
           {"small_glitch.csv", log_text(5e-4, 0.0, false, false)},
           {"fast.csv", log_text(0.0, 0.0, true, false)},
           // At 10 kHz with 1e-7 noise only the 1 mrad floor lets a 0.5 mrad glitch pass.
           {"small_glitch_10khz.csv", log_text(5e-4, 0.0, false, false, 1e-4, 1e-7)},
           // 0.1 m at a 10 ms gap: off the line through its neighbours by 1/12 of it, more
           // than 1/2 a h1 h2 = 5.5 mm; the gap splits the log there.
           {"step_at_gap.csv", log_text(0.0, 0.1, false, true)}}) {
    SCOPED_TRACE(name);
    EXPECT_EQ(error_of([&] { load_joint_log(temp_file(name, text), prismatic, JointLogFormat{}); }), "no error");
  }
}

// Logs as other tools write them. R and spreadsheets quote the header's cells (a comma inside
// quotes is text, "" one quote); ROS's `rostopic echo -p` names columns with dots and % and
// stamps rows in nanoseconds since 1970 beside text columns that are not mapped. A file
// separated by semicolons gets a hint, not only "no column".
TEST(JointLogFile, QuotedCellsTextColumnsAndNanosecondsSince1970) {
  const std::string quoted = temp_file("quoted.csv",
                                       "\"time\",\"pos, a\",\"say \"\"hi\"\"\",\"tau1\"\n"
                                       "0,\"0.5\",x,1\n"
                                       " 0.001 , 0.25 ,\"a, b\",2\n");
  JointLogFormat f;
  f.columns = parse_log_columns("t=\"time\",\"q1=pos, a\"", 1);  // a quoted name; a quoted item may hold a comma
  EXPECT_EQ(f.columns.at("t"), "time");
  EXPECT_EQ(parse_log_columns("tau1=\"effort \"\"j1\"\"\"", 1).at("tau1"), "effort \"j1\"");
  EXPECT_NE(error_of([&] { parse_log_columns("t=\"time, s\"", 1); }).find("quoting the whole item"), std::string::npos);
  EXPECT_EQ(f.columns.at("q1"), "pos, a");
  const JointLog a = load_joint_log(quoted, {false}, f);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a.q(0, 0), 0.5);
  EXPECT_EQ(a.q(1, 0), 0.25);
  EXPECT_EQ(a.tau(1, 0), 2.0);
  // Blanks inside quotes are the name's own.
  const std::string blanks = temp_file("blanks.csv", "t,\" pos b \",tau1\n0,1,0\n0.001,2,0\n");
  JointLogFormat spaced;
  spaced.columns = parse_log_columns("q1=\" pos b \"", 1);
  EXPECT_EQ(spaced.columns.at("q1"), " pos b ");
  EXPECT_EQ(load_joint_log(blanks, {false}, spaced).q(1, 0), 2.0);
  JointLogFormat say = f;
  say.columns["q1"] = "say \"hi\"";  // the "" of the header is one quote; its cells are text
  EXPECT_NE(error_of([&] { load_joint_log(quoted, {false}, say); }).find(":2: column 'say \"hi\"' = 'x'"),
            std::string::npos);

  // 1 kHz for 2 s, stamped from 2026-12-24 in ns: steps of 1 ms to well under a µs.
  std::ostringstream ros;
  ros << "%time,field.header.seq,field.header.frame_id,field.name0,field.position0,field.effort0\n";
  const long long t0 = 1766580000000000000LL;
  for (int k = 0; k <= 2000; ++k)
    ros << t0 + 1000000LL * k << "," << k << ",,panda_joint1," << std::sin(1e-3 * k) << "," << -k << "\n";
  const std::string ros_path = temp_file("ros.csv", ros.str());
  JointLogFormat r;
  r.columns = parse_log_columns("t=%time,q1=field.position0,tau1=field.effort0", 1);
  parse_log_units("t=ns", r);
  const JointLog b = load_joint_log(ros_path, {false}, r);
  ASSERT_EQ(b.size(), 2001u);
  EXPECT_EQ(b.time_scale, 1e-9);
  EXPECT_NEAR(b.t.front(), 1766580000.0, 1e-6);
  double worst = 0.0;
  for (std::size_t k = 1; k < b.size(); ++k) worst = std::max(worst, std::abs(b.t[k] - b.t[k - 1] - 1e-3));
  EXPECT_LT(worst, 1e-6);
  // One segment (no gap), whose grid values are the positions at their times to the
  // printed digits: the 1970 origin costs no accuracy a 1 kHz log can see.
  const std::vector<JointLogSegment> one = uniform_segments(b, -1e300, 1e300);
  ASSERT_EQ(one.size(), 1u);
  ASSERT_GE(one[0].size(), 2000u);
  worst = 0.0;
  for (std::size_t g = 0; g < one[0].size(); ++g)
    worst = std::max(worst, std::abs(one[0].q(static_cast<Eigen::Index>(g), 0) -
                                     std::sin(one[0].t0 - 1766580000.0 + static_cast<double>(g) * one[0].step)));
  EXPECT_LT(worst, 2e-6);

  const std::string semi = temp_file("semi.csv", "t;q1;tau1\n0;0;0\n");
  const std::string e = error_of([&] { load_joint_log(semi, {false}, JointLogFormat{}); });
  EXPECT_NE(e.find("seem separated by semicolons"), std::string::npos) << e;
}

// Velocities in their own unit (`--units q=deg,qd=rad/s`), by default q's unit per second; a
// velocity column in another unit than --units says (deg/s read as rad/s, rad/s read as
// deg/s, mm/s next to positions in m on a prismatic joint) is an Error naming both columns
// and the ratio; a joint that does not move (joint 2) is not checked.
TEST(JointLogFile, VelocityUnitsAreTheirOwnAndAWrongOneIsCaught) {
  // Joint 1 swings 1 rad at 1 rad/s (q = sin t), joint 2 stays still, 1 kHz for 2 s.
  auto write = [](const std::string& name, double q_per_rad, double qd_per_rad) {
    std::ostringstream s;
    s.precision(17);
    s << "t,pos_a,pos_b,vel_a,vel_b,tau1,tau2\n";
    for (int k = 0; k <= 2000; ++k) {
      const double t = 1e-3 * k;
      s << t << "," << std::sin(t) * q_per_rad << ",0.1," << std::cos(t) * qd_per_rad << ",0,0,0\n";
    }
    return temp_file(name, s.str());
  };
  const double deg = 180.0 / kPi;
  JointLogFormat f;
  f.columns = parse_log_columns("q1=pos_a,q2=pos_b,qd1=vel_a,qd2=vel_b", 2);
  JointLogFormat mixed = f, follows = f, wrong = f;
  parse_log_units("q=deg,qd=rad/s", mixed);
  EXPECT_DOUBLE_EQ(mixed.angle_scale, kPi / 180.0);
  EXPECT_DOUBLE_EQ(mixed.angular_velocity_scale, 1.0);
  const JointLog a = load_joint_log(write("mixed.csv", deg, 1.0), {false, false}, mixed);
  EXPECT_NEAR(a.q(1000, 0), std::sin(1.0), 1e-12);
  EXPECT_NEAR(a.qd(1000, 0), std::cos(1.0), 1e-12);
  parse_log_units("q=deg", follows);  // qd follows q: deg/s
  const JointLog b = load_joint_log(write("follows.csv", deg, deg), {false, false}, follows);
  EXPECT_NEAR(b.qd(1000, 0), std::cos(1.0), 1e-12);
  // rad/s velocities read as deg/s (q=deg alone), and deg/s read as rad/s.
  const std::string slow = error_of([&] { load_joint_log(write("slow.csv", deg, 1.0), {false, false}, follows); });
  EXPECT_NE(slow.find("column 'vel_a' (qd1) is on average 0.0175 times the rate of change of column 'pos_a' (q1)"),
            std::string::npos)
      << slow;
  EXPECT_NE(slow.find("--units qd=rad/s"), std::string::npos) << slow;
  parse_log_units("qd=rad/s", wrong);
  const std::string fast = error_of([&] { load_joint_log(write("fast.csv", 1.0, deg), {false, false}, wrong); });
  EXPECT_NE(fast.find("on average 57.3 times"), std::string::npos) << fast;
  const std::string linear = error_of([&] { load_joint_log(write("linear.csv", 1.0, 1000.0), {true, false}, f); });
  EXPECT_NE(linear.find("on average 1e+03 times"), std::string::npos) << linear;
  EXPECT_NE(linear.find("prismatic joint's velocities are in the unit of d"), std::string::npos) << linear;
  // Time in ms read as seconds makes every rate 1000 times too small: the hint names t=ms.
  std::ostringstream ms;
  ms.precision(17);
  ms << "t,pos_a,pos_b,vel_a,vel_b,tau1,tau2\n";
  for (int k = 0; k <= 2000; ++k) ms << k << "," << std::sin(1e-3 * k) << ",0.1," << std::cos(1e-3 * k) << ",0,0,0\n";
  const std::string in_ms = temp_file("in_ms.csv", ms.str());
  const std::string seconds = error_of([&] { load_joint_log(in_ms, {false, false}, f); });
  EXPECT_NE(seconds.find("on average 1e+03 times"), std::string::npos) << seconds;
  EXPECT_NE(seconds.find("if the time column is in milliseconds (a log at 1000 Hz), give --units t=ms"), std::string::npos)
      << seconds;
  JointLogFormat in_ms_format = f;
  parse_log_units("t=ms", in_ms_format);
  EXPECT_NO_THROW(load_joint_log(in_ms, {false, false}, in_ms_format));
  // Microseconds read as milliseconds: every rate 1000 times too small again, and the hint
  // names t=us, not the t=ms given.
  std::ostringstream us;
  us.precision(17);
  us << "t,pos_a,pos_b,vel_a,vel_b,tau1,tau2\n";
  for (int k = 0; k <= 2000; ++k) us << 1000 * k << "," << std::sin(1e-3 * k) << ",0.1," << std::cos(1e-3 * k) << ",0,0,0\n";
  const std::string in_us = error_of([&] { load_joint_log(temp_file("in_us.csv", us.str()), {false, false}, in_ms_format); });
  EXPECT_NE(in_us.find("if the time column is in microseconds (a log at 1000 Hz), give --units t=us"), std::string::npos)
      << in_us;
  EXPECT_EQ(in_us.find("t=ms"), std::string::npos) << in_us;
  // Seconds read as ms: every rate 1000 times too large, over a window of rows still short
  // in the log's own time; the hint is to leave t=ms out.
  const std::string s_as_ms = error_of([&] { load_joint_log(write("in_s.csv", 1.0, 1.0), {false, false}, in_ms_format); });
  EXPECT_NE(s_as_ms.find("on average 0.001 times"), std::string::npos) << s_as_ms;
  EXPECT_NE(s_as_ms.find("if the time column is in seconds (a log at 1000 Hz), leave t=ms out"), std::string::npos)
      << s_as_ms;
}

// Velocities of the wrong sign, of another joint, or never recorded; one column read for two
// keys; a log with more joints than the robot. Two joints swing (q1 = sin t, q2 = 0.5 sin 2t)
// at 1 kHz for 2 s; the right log loads.
TEST(JointLogFile, VelocityDirectionsShapeAndColumnMapsAreChecked) {
  auto write = [](const std::string& name, double s1, bool swap, bool third) {
    std::ostringstream s;
    s.precision(17);
    s << "t,q1,q2," << (third ? "q3," : "") << "qd1,qd2,tau1,tau2\n";
    for (int k = 0; k <= 2000; ++k) {
      const double t = 1e-3 * k, v1 = s1 * std::cos(t), v2 = std::cos(2.0 * t);
      s << t << "," << std::sin(t) << "," << 0.5 * std::sin(2.0 * t) << "," << (third ? "0.2," : "")
        << (swap ? v2 : v1) << "," << (swap ? v1 : v2) << ",0,0\n";
    }
    return temp_file(name, s.str());
  };
  const JointLogFormat f;
  const JointLog ok = load_joint_log(write("dir_ok.csv", 1.0, false, false), {false, false}, f);
  EXPECT_NEAR(ok.qd(1000, 1), std::cos(2.0), 1e-12);
  const std::string negated = error_of([&] { load_joint_log(write("dir_neg.csv", -1.0, false, false), {false, false}, f); });
  EXPECT_NE(negated.find("dir_neg.csv: column 'qd1' (qd1) runs against the rate of change of column 'q1' (q1): their "
                         "correlation is -1"),
            std::string::npos)
      << negated;
  const std::string swapped = error_of([&] { load_joint_log(write("dir_swap.csv", 1.0, true, false), {false, false}, f); });
  EXPECT_NE(swapped.find("column 'qd1' (qd1) follows the rate of change of column 'q2' (q2, correlation 1) rather than "
                         "that of 'q1'"),
            std::string::npos)
      << swapped;
  const std::string zero = error_of([&] { load_joint_log(write("dir_zero.csv", 0.0, false, false), {false, false}, f); });
  EXPECT_NE(zero.find("column 'qd1' (qd1) is 0 on every row while column 'q1' (q1) moves"), std::string::npos) << zero;
  // A slow joint with noisy positions and a clean velocity, in phase with another joint: its
  // own correlation is low and its velocity follows the other's rate, but not the other way
  // round; not a swap (q1 = 0.05 sin t with σ = 2 mrad, q2 = 0.5 sin t).
  {
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0.0, 2e-3);
    std::ostringstream slow;
    slow.precision(17);
    slow << "t,q1,q2,qd1,qd2,tau1,tau2\n";
    for (int k = 0; k <= 2000; ++k) {
      const double t = 1e-3 * k;
      slow << t << "," << 0.05 * std::sin(t) + noise(rng) << "," << 0.5 * std::sin(t) << "," << 0.05 * std::cos(t)
           << "," << 0.5 * std::cos(t) << ",0,0\n";
    }
    EXPECT_NO_THROW(load_joint_log(temp_file("dir_slow.csv", slow.str()), {false, false}, f));
  }
  // A column read for two keys: mapped for one, the other's default name.
  JointLogFormat twice;
  twice.columns = parse_log_columns("q1=q2", 2);
  const std::string both = error_of([&] { load_joint_log(write("dir_twice.csv", 1.0, false, false), {false, false}, twice); });
  EXPECT_NE(both.find("dir_twice.csv:1: column 'q2' would be read for both q1 (--columns q1=q2) and q2 (q2's default "
                      "column)"),
            std::string::npos)
      << both;
  // A log of three joints on a robot of two, by the default names; mapped, it loads.
  const std::string wide = write("dir_wide.csv", 1.0, false, true);
  const std::string more = error_of([&] { load_joint_log(wide, {false, false}, f); });
  EXPECT_NE(more.find("dir_wide.csv:1: the log has a column 'q3', and this robot has 2 joints (q1..q2)"), std::string::npos)
      << more;
  JointLogFormat mapped;
  mapped.columns = parse_log_columns("q1=q1,q2=q2", 2);
  EXPECT_NEAR(load_joint_log(wide, {false, false}, mapped).q(1000, 0), std::sin(1.0), 1e-12);
}

// With the robot's limits known: positions beyond them by more than a quarter of the range
// (at least 1 rad or 0.1 m; degrees read as radians, mm as m) and torques above ten times the
// effort limit are input errors with the unit hint; a log inside them loads. q1 = sin t,
// q2 = 0.5 sin 2t, 1 kHz, 2 s.
TEST(JointLogFile, PositionsFarBeyondTheLimitsAndTorquesFarAboveTheEffortAreUnitErrors) {
  auto write = [](const std::string& name, double q_scale, double tau_at_1000) {
    std::ostringstream s;
    s.precision(17);
    s << "t,q1,q2,tau1,tau2\n";
    for (int k = 0; k <= 2000; ++k) {
      const double t = 1e-3 * k;
      s << t << "," << q_scale * std::sin(t) << "," << 0.5 * std::sin(2.0 * t) << "," << (k == 1000 ? tau_at_1000 : 1.0)
        << ",0\n";
    }
    return temp_file(name, s.str());
  };
  JointLogFormat f;
  f.lower = {-0.9, -1.0};  // q1 reaches sin(1.57) = 1: beyond by 0.1, within a quarter of the range (0.45)
  f.upper = {0.9, 1.0};
  f.effort = {20.0, 20.0};
  const JointLog ok = load_joint_log(write("lim_ok.csv", 1.0, 150.0), {false, false}, f);
  EXPECT_EQ(ok.tau(1000, 0), 150.0);
  const std::string deg = error_of([&] { load_joint_log(write("lim_deg.csv", 180.0 / kPi, 1.0), {false, false}, f); });
  EXPECT_NE(deg.find("lim_deg.csv:"), std::string::npos) << deg;
  EXPECT_NE(deg.find(": column 'q1' (q1): "), std::string::npos) << deg;
  EXPECT_NE(deg.find("rad is beyond joint 1's limits [-0.9, 0.9] rad by more than 1 rad: check the robot file's "
                     "limits and the log's zero, or are the positions in degrees? (--units q=deg)"),
            std::string::npos)
      << deg;
  const std::string mm = error_of([&] { load_joint_log(write("lim_mm.csv", 1000.0, 1.0), {true, false}, f); });
  EXPECT_NE(mm.find("m by more than 0.45 m: check the robot file's limits and the log's zero, or are the positions in "
                    "mm? (--units d=mm)"),
            std::string::npos)
      << mm;
  // Degrees already given: no unit hint. Limits without width (a URDF <limit> without lower
  // and upper reads as [0, 0]): not checked.
  JointLogFormat in_deg = f;
  parse_log_units("q=deg", in_deg);
  const std::string given = error_of([&] { load_joint_log(write("lim_given.csv", 3600.0, 1.0), {false, false}, in_deg); });
  EXPECT_NE(given.find("check the robot file's limits and the log's zero"), std::string::npos) << given;
  EXPECT_EQ(given.find("degrees"), std::string::npos) << given;
  JointLogFormat no_width = f;
  no_width.lower = {0.0, 0.0};
  no_width.upper = {0.0, 0.0};
  EXPECT_NO_THROW(load_joint_log(write("lim_zero.csv", 1.0, 1.0), {false, false}, no_width));
  const std::string big = error_of([&] { load_joint_log(write("lim_tau.csv", 1.0, 1e30), {false, false}, f); });
  EXPECT_NE(big.find("lim_tau.csv:1002: column 'tau1' (tau1): 1e+30 N m is above 10 times joint 1's effort limit 20 N m"),
            std::string::npos)
      << big;
  // Without limits (a log read for no robot), nothing is checked.
  EXPECT_NO_THROW(load_joint_log(write("lim_none.csv", 180.0 / kPi, 1e30), {false, false}, JointLogFormat{}));
}

// A 5 ms gap (4 samples missing at 1 kHz) splits the log; a jittered stretch is resampled on
// the grid by linear interpolation (exact on a linear signal).
TEST(JointLogFile, GapsSplitTheLogAndJitterIsResampled) {
  JointLog log;
  log.source = "synthetic";
  std::vector<double> t;
  for (int k = 0; k < 100; ++k) t.push_back(k * 1e-3 + (k % 2 ? 2e-4 : 0.0));  // jitter of 0.2 steps
  for (int k = 0; k < 100; ++k) t.push_back(0.104 + k * 1e-3);                // after a 5 ms step
  log.t = t;
  log.q.resize(static_cast<Eigen::Index>(t.size()), 1);
  log.tau.resize(log.q.rows(), 1);
  for (std::size_t k = 0; k < t.size(); ++k) {
    log.q(static_cast<Eigen::Index>(k), 0) = 2.0 * t[k] + 1.0;
    log.tau(static_cast<Eigen::Index>(k), 0) = -t[k];
    log.rows.push_back(k + 2);
  }
  JointLogLayout layout;
  const auto segs = uniform_segments(log, -1.0, 1.0, &layout);
  ASSERT_EQ(segs.size(), 2u);
  EXPECT_EQ(layout.gaps, 1);
  EXPECT_NEAR(layout.longest_gap, 0.104 - t[99], 1e-12);  // the last jittered sample to the next stretch
  EXPECT_TRUE(layout.resampled);
  EXPECT_NEAR(layout.step, 1e-3, 1e-12);
  EXPECT_EQ(segs[1].first_row, 102u);
  for (const auto& s : segs)
    for (Eigen::Index k = 0; k < s.q.rows(); ++k) {
      const double tk = s.t0 + static_cast<double>(k) * s.step;
      EXPECT_NEAR(s.q(k, 0), 2.0 * tk + 1.0, 1e-12);
      EXPECT_NEAR(s.tau(k, 0), -tk, 1e-12);
    }
  // A window: only the samples in [0.05, 0.15) s.
  const auto part = uniform_segments(log, 0.05, 0.15);
  ASSERT_EQ(part.size(), 2u);
  EXPECT_GE(part[0].t0, 0.05);
  // The log's own samples are kept beside the grid, and differentiate returns its result at
  // their times with τ as measured there (none interpolated): here the jittered times, with
  // q = 2t + 1 (linear, so interpolated exactly) and τ = −t of each sample itself.
  ASSERT_EQ(segs[0].sample_t.size(), 100u);
  const DifferentiatedSegment at_log = differentiate(segs[0], DerivativeMethod::kSavitzkyGolay, 100.0);
  const std::size_t trim = derivative_trim(DerivativeMethod::kSavitzkyGolay, 1e-3, 100.0);
  ASSERT_GE(at_log.size(), 100u - 2 * trim - 1);
  for (std::size_t k = 0; k < at_log.size(); ++k) {
    const double tk = at_log.t[k];
    EXPECT_NE(std::find(t.begin(), t.end(), tk), t.end()) << "not a log time: " << tk;
    EXPECT_NEAR(at_log.q(static_cast<Eigen::Index>(k), 0), 2.0 * tk + 1.0, 1e-9);
    EXPECT_NEAR(at_log.qd(static_cast<Eigen::Index>(k), 0), 2.0, 1e-6);
    EXPECT_EQ(at_log.tau(static_cast<Eigen::Index>(k), 0), -tk);
  }
  EXPECT_TRUE(std::any_of(at_log.t.begin(), at_log.t.end(), [](double x) { return std::fmod(x * 1e4 + 0.5, 10.0) > 1.0; }));
  // Single missing rows (a step of 2) are bridged on the grid and simply have no sample.
  JointLog holes = log;
  for (const std::size_t drop : {150u, 120u}) {  // the samples at 0.154 and 0.124 s
    holes.t.erase(holes.t.begin() + static_cast<std::ptrdiff_t>(drop));
    holes.rows.erase(holes.rows.begin() + static_cast<std::ptrdiff_t>(drop));
  }
  holes.q.resize(static_cast<Eigen::Index>(holes.t.size()), 1);
  holes.tau.resize(holes.q.rows(), 1);
  for (std::size_t k = 0; k < holes.t.size(); ++k) {
    holes.q(static_cast<Eigen::Index>(k), 0) = 2.0 * holes.t[k] + 1.0;
    holes.tau(static_cast<Eigen::Index>(k), 0) = -holes.t[k];
  }
  JointLogLayout with_holes;
  const auto h = uniform_segments(holes, -1.0, 1.0, &with_holes);
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(with_holes.gaps, 1);
  EXPECT_EQ(h[1].size(), 100u);        // the grid bridges both
  EXPECT_EQ(h[1].sample_t.size(), 98u);  // the log has 98 rows there
  const DifferentiatedSegment d = differentiate(h[1], DerivativeMethod::kFilter, 100.0);
  ASSERT_EQ(d.size(), 100u - 2 * derivative_trim(DerivativeMethod::kFilter, 1e-3, 100.0) - 2);
  for (std::size_t k = 0; k < d.size(); ++k) {
    EXPECT_GT(std::abs(d.t[k] - 0.124), 1e-9);
    EXPECT_GT(std::abs(d.t[k] - 0.154), 1e-9);
    EXPECT_EQ(d.tau(static_cast<Eigen::Index>(k), 0), -d.t[k]);
  }
}

Ur5 ur5_with_drives() {
  ChainDescription d = testing::dh_with_drives("ur5.yaml");
  for (std::size_t i = 0; i < d.joints.size(); ++i)  // asymmetric: an offset of ±0.5 N m with the sign of q̇
    d.joints[i].friction.coulomb_negative = i < 3 ? 3.0 : 1.2;
  return Ur5(d);
}

// The UR5 plant's raw log: 16 s of the default excitation, encoders σ = 1e-5 rad, torque
// σ = 0.05 N m; q̇ and q̈ are left to the log reader.
const ChainIdentificationLog<6>& ur5_raw_log() {
  static const ChainIdentificationLog<6> raw = [] {
    const Ur5 nominal = ur5_with_drives();
    const Ur5 plant = nominal.with_payload(3.0, Eigen::Vector3d(0.0, 0.0, 0.05), Eigen::Matrix3d::Identity() * 0.01);
    ChainIdentificationSettings s;
    s.noise_q = Eigen::VectorXd::Constant(6, 1e-5);
    const auto ex = design_chain_excitation(nominal, s.period, s.harmonics, s.seed);
    return simulate_chain_raw_log(plant, nominal, ex, 16.0, s, 11u);
  }();
  return raw;
}

// A joint that never moves in the log: an input error naming a base parameter it leaves
// unexcited and the joint (it was a NumericalFailure about "base parameter 0").
TEST(LogIdentification, AJointThatNeverMovesIsNamed) {
  const Ur5 nominal = ur5_with_drives();
  JointLog log = joint_log_of(ur5_raw_log(), "ur5_raw");
  log.q.col(3).setConstant(0.3);
  std::string message = "no error";
  try {
    identify_chain_from_log(nominal, log, nullptr, ChainLogSettings{}, ChainIdentificationSettings{});
  } catch (const Error& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("ur5_raw: the data do not excite base parameter "), std::string::npos) << message;
  EXPECT_NE(message.find("its regressor column is zero; joint(s) '" + nominal.joint_names()[3] + "' do not move in them"),
            std::string::npos)
      << message;
}

// Identification from the log: the last quarter held out; on it the RMS of the raw measured
// torque minus the prediction is within [0.9, 1.2] σ on every joint, with both derivative
// estimators and with the consistent fit, which is physical on every link.
TEST(LogIdentification, HeldOutBlockValidatesAtTheTorqueNoise) {
  const Ur5 nominal = ur5_with_drives();
  const JointLog log = joint_log_of(ur5_raw_log(), "ur5_raw");
  for (const DerivativeMethod m : {DerivativeMethod::kFilter, DerivativeMethod::kSavitzkyGolay}) {
    ChainLogSettings ls;
    ls.derivatives = m;
    ChainIdentificationSettings s;
    s.consistent = true;
    const ChainIdentification<Ur5> r = identify_chain_from_log(nominal, log, nullptr, ls, s);
    EXPECT_TRUE(r.from_log);
    EXPECT_FALSE(r.log.resampled);  // on its grid, though the median step is a hair off 1 ms
    EXPECT_TRUE(r.physically_consistent) << r.consistent_report;
    EXPECT_TRUE(r.log.cutoff_from_spectrum);
    EXPECT_GT(r.log.cutoff, 1.0);
    EXPECT_NEAR(r.log.split_time, 12.0, 1e-9);
    for (int j = 0; j < 6; ++j) {
      EXPECT_GT(r.validation_rms_torque(j), 0.9 * 0.05) << choice_name(m) << " joint " << j;
      EXPECT_LT(r.validation_rms_torque(j), 1.2 * 0.05) << choice_name(m) << " joint " << j;
    }
    for (double t : r.validation.t) ASSERT_GE(t, 12.0);  // no held-out sample was fitted
    for (double t : r.data.t) ASSERT_LT(t, 12.0);
    // The nominal model's RMS on the held-out samples, recomputed as Y_b F π_nominal: it does
    // not know the 3 kg payload (about 21 N m on joint 2 and 9 N m on joint 3).
    const Eigen::VectorXd rms = testing::nominal_rms_by_base_regressor(r, nominal);
    for (int j = 0; j < 6; ++j)
      EXPECT_NEAR(r.nominal_validation_rms_torque(j), rms(j), 1e-9 * (1.0 + rms(j))) << "joint " << j;
    EXPECT_GT(r.nominal_validation_rms_torque.maxCoeff(), 20.0 * r.validation_rms_torque.maxCoeff());
  }
}

// The UR5 log's first 0.7 s: joint 5 turns one way only, so its F_c+ column is zero; the
// error names the log and says why, not only "every joint must move" (joint 5 does).
TEST(LogIdentification, AJointThatTurnsOneWayOnlyLeavesACoulombColumnUnexcited) {
  const Ur5 nominal = ur5_with_drives();
  const JointLog log = joint_log_of(ur5_raw_log(), "ur5_raw");
  JointLog start = log;
  const std::size_t m = 700;
  start.source = "ur5_start";
  start.t.resize(m);
  start.rows.resize(m);
  start.q = log.q.topRows(m);
  start.tau = log.tau.topRows(m);
  std::string message = "no error";
  try {
    identify_chain_from_log(nominal, start, &log, ChainLogSettings{}, ChainIdentificationSettings{});
  } catch (const Error& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("ur5_start: the data do not excite base parameter 47 (Fc+5): its regressor column is zero; a "
                         "Coulomb coefficient's column is zero where its joint never moves that way"),
            std::string::npos)
      << message;
}

// The held-out block is the last share of the recorded time, pauses not counted: two
// recordings 1000 s apart in one log once put the split in the pause (at 0.75 of 1016 s), so
// the fit took 8 s and the held-out block 8 s; a pause early on left a fit too short to excite
// every parameter (a NumericalFailure with generated data's hint, exit 1).
TEST(LogIdentification, TheHeldOutBlockIsTheLastShareOfTheRecordedTimeNotOfItsPauses) {
  JointLog even;
  for (int k = 0; k <= 1000; ++k) even.t.push_back(1e-3 * k);  // 1 s without a gap
  EXPECT_DOUBLE_EQ(recorded_time_split(even, 0.25), even.t.front() + 0.75 * (even.t.back() - even.t.front()));
  JointLog paused = even;
  for (int k = 0; k <= 3000; ++k) paused.t.push_back(1000.0 + 1e-3 * k);  // 3 s after a pause
  // Recorded: 1 s and 3 s; the last quarter of the 4 s begins 2 s into the second recording.
  EXPECT_NEAR(recorded_time_split(paused, 0.25), 1002.0, 1e-9);
  EXPECT_NEAR(recorded_time_split(paused, 0.5), 1001.0, 1e-9);  // 1 s of each fitted
  EXPECT_NEAR(recorded_time_split(paused, 0.9), 0.4, 1e-9);     // 0.4 s fitted, all in the first
  // A few missing samples (a gap of 5 or 40 ms) are recorded time: the split without them.
  for (const double gap : {0.005, 0.04}) {
    JointLog holes = even;
    for (int k = 0; k <= 1000; ++k) holes.t.push_back(1.0 + gap + 1e-3 * k);
    EXPECT_DOUBLE_EQ(recorded_time_split(holes, 0.25), 0.75 * holes.t.back()) << gap;
  }

  const Ur5 nominal = ur5_with_drives();
  JointLog log = joint_log_of(ur5_raw_log(), "ur5_raw");
  for (double& t : log.t)
    if (t >= 8.0) t += 1000.0;
  const ChainIdentification<Ur5> r = identify_chain_from_log(nominal, log, nullptr, ChainLogSettings{}, ChainIdentificationSettings{});
  EXPECT_EQ(r.log.gaps, 1);
  EXPECT_NEAR(r.log.split_time, 1012.0, 2e-3);  // 12 s of the 16 s recorded: 4 s into the second
  const double held_out = r.log.validation_seconds / (r.log.fit_seconds + r.log.validation_seconds);
  EXPECT_NEAR(held_out, 0.25, 0.01);
  for (int j = 0; j < 6; ++j) {
    EXPECT_GT(r.validation_rms_torque(j), 0.9 * 0.05) << "joint " << j;
    EXPECT_LT(r.validation_rms_torque(j), 1.2 * 0.05) << "joint " << j;
  }
}

// The nominal model's held-out RMS on a log of a plant that is the nominal model itself (its
// drives with the asymmetric Coulomb friction, no payload, no offsets): without any fit its
// prediction on the log's filtered derivatives is within [0.9, 1.2] σ on every joint, as the
// identified model's is (observed 0.99–1.02 σ for both).
TEST(LogIdentification, ANominalModelThatIsThePlantPredictsTheLogAtTheNoise) {
  const Ur5 nominal = ur5_with_drives();
  ChainIdentificationSettings s;
  s.noise_q = Eigen::VectorXd::Constant(6, 1e-5);
  const auto ex = design_chain_excitation(nominal, s.period, s.harmonics, s.seed);
  const JointLog log = joint_log_of(simulate_chain_raw_log(nominal, nominal, ex, 16.0, s, 11u), "nominal_raw");
  const ChainIdentification<Ur5> r = identify_chain_from_log(nominal, log, nullptr, ChainLogSettings{}, s);
  ASSERT_EQ(r.nominal_validation_rms_torque.size(), 6);
  for (int j = 0; j < 6; ++j) {
    EXPECT_GT(r.nominal_validation_rms_torque(j), 0.9 * 0.05) << "joint " << j;
    EXPECT_LT(r.nominal_validation_rms_torque(j), 1.2 * 0.05) << "joint " << j;
    EXPECT_GT(r.validation_rms_torque(j), 0.9 * 0.05) << "joint " << j;
    EXPECT_LT(r.validation_rms_torque(j), 1.2 * 0.05) << "joint " << j;
  }
}

// Single rows missing from the log, among them the row at every reversal of a joint (where
// its Coulomb friction jumps by 6 or 2.4 N m): no torque is interpolated across the jump, the
// fit and the validation take the log's own rows, and the held-out RMS stays within
// [0.9, 1.2] σ on every joint. (With the missing rows' torque interpolated: 2.0–2.3 σ on
// joints 1–3.)
TEST(LogIdentification, MissingRowsAtTheCoulombJumpsAreLeftOut) {
  const Ur5 nominal = ur5_with_drives();
  const auto& raw = ur5_raw_log();
  const JointLog full = joint_log_of(raw, "ur5_dropped");
  std::vector<bool> drop(raw.size(), false);
  int reversals = 0;
  for (std::size_t k = 1; k + 1 < raw.size(); ++k) {
    bool reverses = false;
    for (int j = 0; j < 6; ++j) reverses = reverses || (raw.qd[k](j) > 0.0) != (raw.qd[k - 1](j) > 0.0);
    reversals += reverses ? 1 : 0;
    if ((reverses || k % 50 == 0) && !drop[k - 1]) drop[k] = true;  // single rows only
  }
  ASSERT_GT(reversals, 40);
  JointLog log;
  log.source = full.source;
  std::vector<Eigen::Index> kept;
  for (std::size_t k = 0; k < raw.size(); ++k)
    if (!drop[k]) kept.push_back(static_cast<Eigen::Index>(k));
  log.q.resize(static_cast<Eigen::Index>(kept.size()), 6);
  log.tau.resize(log.q.rows(), 6);
  for (std::size_t i = 0; i < kept.size(); ++i) {
    log.t.push_back(full.t[static_cast<std::size_t>(kept[i])]);
    log.rows.push_back(full.rows[static_cast<std::size_t>(kept[i])]);
    log.q.row(static_cast<Eigen::Index>(i)) = full.q.row(kept[i]);
    log.tau.row(static_cast<Eigen::Index>(i)) = full.tau.row(kept[i]);
  }
  const int dropped = static_cast<int>(raw.size() - kept.size());
  ChainIdentificationSettings s;
  s.friction = FrictionFit::kCoulomb;
  const ChainIdentification<Ur5> r = identify_chain_from_log(nominal, log, nullptr, {}, s);
  EXPECT_EQ(r.log.gaps, 0);
  ASSERT_GT(dropped, 300);
  // Every fitted and validated sample is one of the log's rows, none a missing one.
  std::vector<double> missing;
  for (std::size_t k = 0; k < raw.size(); ++k)
    if (drop[k]) missing.push_back(raw.t[k]);
  for (const std::vector<double>* times : {&r.data.t, &r.validation.t})
    for (double t : *times) {
      ASSERT_TRUE(std::binary_search(log.t.begin(), log.t.end(), t)) << t;
      ASSERT_FALSE(std::binary_search(missing.begin(), missing.end(), t)) << t;
    }
  for (int j = 0; j < 6; ++j) {
    EXPECT_GT(r.validation_rms_torque(j), 0.9 * 0.05) << "joint " << j;
    EXPECT_LT(r.validation_rms_torque(j), 1.2 * 0.05) << "joint " << j;
  }
}

// A log whose rows come up to 0.4 steps off the 1 kHz grid (the plant simulated at 0.1 ms,
// each row taken at its own jittered time, its own noise): q is resampled for the filter, but
// the torque is taken at the rows' own times, so the held-out RMS stays within [0.9, 1.2] σ.
// (With the torque resampled too: 0.80–0.87 σ without Coulomb friction, averaging two rows'
// noise, and up to 1.4 σ with it, across its jumps.)
TEST(LogIdentification, AJitteredLogIsFittedAtItsOwnTimes) {
  const Ur5 nominal = ur5_with_drives();
  const Ur5 plant = nominal.with_payload(3.0, Eigen::Vector3d(0.0, 0.0, 0.05), Eigen::Matrix3d::Identity() * 0.01);
  ChainIdentificationSettings s;
  s.noise_q = Eigen::VectorXd::Constant(6, 1e-5);
  s.step = 1e-4;
  const auto ex = design_chain_excitation(nominal, s.period, s.harmonics, s.seed);
  const ChainIdentificationLog<6> fine = simulate_chain_raw_log(plant, nominal, ex, 16.0, s, 11u);
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> jitter(-4, 4);  // in 0.1 ms steps
  JointLog log;
  log.source = "jittered";
  std::vector<std::size_t> rows;
  for (std::size_t k = 10; k + 10 < fine.size(); k += 10) rows.push_back(static_cast<std::size_t>(static_cast<int>(k) + jitter(rng)));
  log.q.resize(static_cast<Eigen::Index>(rows.size()), 6);
  log.tau.resize(log.q.rows(), 6);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    log.t.push_back(fine.t[rows[i]]);
    log.rows.push_back(i + 2);
    log.q.row(static_cast<Eigen::Index>(i)) = fine.q[rows[i]].transpose();
    log.tau.row(static_cast<Eigen::Index>(i)) = fine.tau[rows[i]].transpose();
  }
  ChainIdentificationSettings fit;
  fit.friction = FrictionFit::kCoulomb;
  const ChainIdentification<Ur5> r = identify_chain_from_log(nominal, log, nullptr, {}, fit);
  EXPECT_TRUE(r.log.resampled);
  EXPECT_EQ(r.log.gaps, 0);
  for (int j = 0; j < 6; ++j) {
    EXPECT_GT(r.validation_rms_torque(j), 0.9 * 0.05) << "joint " << j;
    EXPECT_LT(r.validation_rms_torque(j), 1.2 * 0.05) << "joint " << j;
  }
}

// The same log written as a user's file would be — columns time/pos_i/eff_i, t in ms, q in
// degrees, 1 kHz — with 4 rows cut out (a 5 ms step), read with the column map and units:
// the well-excited base parameters (relative std dev below 2 %) within 1 % of those of the
// clean log read in SI, and the gap is seen.
TEST(LogIdentification, RenamedColumnsDegreesAndAGapGiveTheSameModel) {
  const Ur5 nominal = ur5_with_drives();
  const auto& raw = ur5_raw_log();
  const std::string path = ::testing::TempDir() + "/ur5_user_log.csv";
  {
    std::ofstream out(path);
    out.precision(17);
    out << "time";
    for (int i = 0; i < 6; ++i) out << ",pos_" << i;
    for (int i = 0; i < 6; ++i) out << ",eff_" << i;
    out << "\n";
    for (std::size_t k = 0; k < raw.size(); ++k) {
      if (k >= 5000 && k < 5004) continue;  // the gap
      out << raw.t[k] * 1e3;
      for (int i = 0; i < 6; ++i) out << "," << raw.q[k](i) * 180.0 / kPi;
      for (int i = 0; i < 6; ++i) out << "," << raw.tau[k](i);
      out << "\n";
    }
  }
  JointLogFormat f;
  std::string map = "t=time";
  for (int i = 0; i < 6; ++i) map += ",q" + std::to_string(i + 1) + "=pos_" + std::to_string(i);
  for (int i = 0; i < 6; ++i) map += ",tau" + std::to_string(i + 1) + "=eff_" + std::to_string(i);
  f.columns = parse_log_columns(map, 6);
  parse_log_units("t=ms,q=deg", f);
  const JointLog user = load_joint_log(path, std::vector<bool>(6, false), f);
  ChainLogSettings ls;
  ls.cutoff = 20.0;
  const ChainIdentificationSettings s;
  const ChainIdentification<Ur5> clean = identify_chain_from_log(nominal, joint_log_of(raw, "clean"), nullptr, ls, s);
  const ChainIdentification<Ur5> r = identify_chain_from_log(nominal, user, nullptr, ls, s);
  EXPECT_EQ(r.log.gaps, 1);
  EXPECT_EQ(r.log.fit_segments, 2);
  EXPECT_NEAR(r.log.longest_gap, 5e-3, 1e-9);
  int checked = 0;
  for (int i = 0; i < clean.base.rank; ++i) {
    if (clean.std_dev(i) > 0.02 * std::abs(clean.estimate(i))) continue;
    ++checked;
    EXPECT_NEAR(r.estimate(i), clean.estimate(i), 0.01 * std::abs(clean.estimate(i))) << clean.base.names[static_cast<std::size_t>(i)];
  }
  EXPECT_GE(checked, 20);
  std::remove(path.c_str());
}

// Issue 14's must-show on the Panda: the problem's robot with viscous and symmetric Coulomb
// friction on every joint, a torque offset per joint, the 3 kg payload, torque noise
// σ = 0.05 N m, encoders σ = 1e-5 rad; q̇ and q̈ from the filter alone; the consistent fit with
// the Coulomb friction and offsets: physical on every link, and on the held-out last quarter
// the RMS of raw measured minus predicted torque within [0.9, 1.2] σ on every joint.
TEST(LogIdentification, PandaHeldOutBlockAtTheNoiseWithFrictionAndOffsets) {
  const Problem p = load_problem(std::string(ROBOTUNE_SOURCE_DIR) + "/problems/panda_redundant.yaml");
  ChainDescription d = p.robot.file->chain;
  for (std::size_t i = 0; i < d.joints.size(); ++i) {
    d.joints[i].friction.viscous = i < 4 ? 2.0 : 0.6;
    d.joints[i].friction.coulomb = d.joints[i].friction.coulomb_negative = i < 4 ? 1.5 : 0.5;
  }
  using Panda = SerialChain<double, 7>;
  const Panda nominal(d);
  const Panda plant = nominal.with_payload(3.0, Eigen::Vector3d(0.0, 0.0, 0.05), Eigen::Matrix3d::Identity() * 0.01);
  ChainIdentificationSettings s;
  s.noise_q = Eigen::VectorXd::Constant(7, 1e-5);
  s.torque_offset = Eigen::VectorXd::LinSpaced(7, 0.4, -0.2);
  const auto ex = design_chain_excitation(nominal, s.period, s.harmonics, s.seed);
  const auto raw = simulate_chain_raw_log(plant, nominal, ex, 16.0, s, 21u);
  s.friction = FrictionFit::kCoulomb;
  s.consistent = true;
  const ChainIdentification<Panda> r = identify_chain_from_log(nominal, joint_log_of(raw, "panda"), nullptr, {}, s);
  EXPECT_TRUE(r.physically_consistent) << r.consistent_report;
  for (int j = 0; j < 7; ++j) {
    EXPECT_GT(r.validation_rms_torque(j), 0.9 * 0.05) << j;
    EXPECT_LT(r.validation_rms_torque(j), 1.2 * 0.05) << j;
  }
}

TEST(LogIdentification, ALogOfAnotherJointCountOrTooShortIsAnErrorNamingIt) {
  const Ur5 nominal = ur5_with_drives();
  JointLog two;
  two.source = "two.csv";
  two.t = {0.0, 1e-3};
  two.q.setZero(2, 2);
  two.tau.setZero(2, 2);
  two.rows = {2, 3};
  EXPECT_NE(error_of([&] { identify_chain_from_log(nominal, two, nullptr, {}, {}); }).find("two.csv: the log has 2 joints, the robot 6"),
            std::string::npos);
  ChainIdentificationLog<6> raw = ur5_raw_log();
  raw.t.resize(150);  // 0.15 s: the filter's ends (0.1 s each) leave nothing
  raw.q.resize(150);
  raw.tau.resize(150);
  ChainLogSettings at20;
  at20.cutoff = 20.0;  // 0.1 s dropped at each end of each part
  const std::string e = error_of([&] { identify_chain_from_log(nominal, joint_log_of(raw, "short.csv"), nullptr, at20, {}); });
  EXPECT_NE(e.find("short.csv"), std::string::npos) << e;
  EXPECT_NE(e.find("usable samples"), std::string::npos) << e;
  // A 1 kHz log whose time is in ms, read as seconds: sampled every second, too coarse to
  // differentiate; the error says so and names the likely cause (not a cutoff nobody set).
  JointLog ms = joint_log_of(ur5_raw_log(), "ms.csv");
  for (double& t : ms.t) t *= 1e3;
  const std::string slow = error_of([&] { identify_chain_from_log(nominal, ms, nullptr, {}, {}); });
  EXPECT_NE(slow.find("ms.csv: sampled every 1 s (1 Hz), too coarse to differentiate"), std::string::npos) << slow;
  EXPECT_NE(slow.find("if the time column is in milliseconds (a log at 1000 Hz), give --units t=ms"), std::string::npos)
      << slow;
  EXPECT_EQ(slow.find("t=us"), std::string::npos) << slow;  // a 1 MHz log: not plausible
  // The same log in ns, read as ms (--units t=ms): the hint is t=ns.
  JointLog ns = joint_log_of(ur5_raw_log(), "ns.csv");
  for (double& t : ns.t) t *= 1e6;
  ns.time_scale = 1e-3;
  const std::string in_ns = error_of([&] { identify_chain_from_log(nominal, ns, nullptr, {}, {}); });
  EXPECT_NE(in_ns.find("if the time column is in nanoseconds (a log at 1000 Hz), give --units t=ns"), std::string::npos)
      << in_ns;
  EXPECT_EQ(in_ns.find("t=ms"), std::string::npos) << in_ns;
  // A log in s read as ms (--units t=ms): sampled at 1 MHz, an error too, whose hint is to
  // leave t=ms out.
  JointLog s_as_ms = joint_log_of(ur5_raw_log(), "s.csv");
  for (double& t : s_as_ms.t) t *= 1e-3;
  s_as_ms.time_scale = 1e-3;
  const std::string fine = error_of([&] { identify_chain_from_log(nominal, s_as_ms, nullptr, {}, {}); });
  EXPECT_NE(fine.find("s.csv: sampled every 1e-06 s (1e+06 Hz), faster than a robot's joint log is recorded"),
            std::string::npos)
      << fine;
  EXPECT_NE(fine.find("if the time column is in seconds (a log at 1000 Hz), leave t=ms out"), std::string::npos) << fine;
  ChainLogSettings bad;
  bad.validation_fraction = 0.95;
  EXPECT_NE(error_of([&] { identify_chain_from_log(nominal, joint_log_of(ur5_raw_log(), "x"), nullptr, bad, {}); })
                .find("identification.validation_fraction = 0.95"),
            std::string::npos);
}

}  // namespace
}  // namespace robotune
