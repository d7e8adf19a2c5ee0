#include "robotune/identification/joint_log.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <fstream>
#include <set>
#include <sstream>

#include <Eigen/QR>
#include <unsupported/Eigen/FFT>
#include <yaml-cpp/yaml.h>

#include "robotune/error.hpp"
#include "robotune/identification/data_log.hpp"
#include "identification/position_jumps.hpp"
#include "io/csv_cells.hpp"
#include "robotune/io/input_file.hpp"
#include "robotune/io/interrupt.hpp"
#include "robotune/types.hpp"

namespace robotune {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r"), e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

std::set<std::string> log_keys(int joints) {
  std::set<std::string> keys{"t"};
  for (int i = 1; i <= joints; ++i)
    for (const char* p : {"q", "qd", "tau"}) keys.insert(p + std::to_string(i));
  return keys;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

std::map<std::string, std::string> parse_log_columns(const std::string& text, int joints) {
  const std::set<std::string> keys = log_keys(joints);
  std::vector<std::pair<std::string, std::string>> pairs;
  std::string where = "--columns";
  if (ends_with(text, ".yaml") || ends_with(text, ".yml")) {
    where = text;
    YAML::Node root;
    try {
      root = YAML::Load(read_input_file(text, "column map"));
    } catch (const YAML::Exception& e) {
      throw Error(text + ":" + std::to_string(e.mark.line + 1) + ": not a YAML map of log columns: " + e.msg);
    }
    if (!root.IsMap()) throw Error(text + ": a column map is a YAML map, key: column (e.g. q1: pos_0)");
    for (const auto& kv : root) {
      if (!kv.second.IsScalar())
        throw Error(text + ":" + std::to_string(kv.second.Mark().line + 1) + ": " + kv.first.as<std::string>() +
                    ": the column name must be text");
      pairs.emplace_back(kv.first.as<std::string>(), kv.second.as<std::string>());
    }
  } else {
    for (const std::string& item : split_csv_line(text)) {
      if (item.empty()) continue;
      const auto eq = item.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
        throw Error("--columns '" + item + "': expected key=column (e.g. q1=pos_0)");
      std::string column = trim(item.substr(eq + 1));
      if (column.size() >= 2 && column.front() == '"' && column.back() == '"') {  // t="time (s)"; "" is one quote
        std::string name;
        for (std::size_t i = 1; i + 1 < column.size(); ++i) {
          name += column[i];
          if (column[i] == '"' && column[i + 1] == '"') ++i;
        }
        column = name;
      } else if (column.find('"') != std::string::npos) {
        throw Error("--columns '" + item + "': a column name that holds a comma is given by quoting the whole item, "
                    "\"q1=pos, 0\"");
      }
      pairs.emplace_back(trim(item.substr(0, eq)), column);
    }
  }
  std::map<std::string, std::string> out;
  std::map<std::string, std::string> used;  // column → key
  for (const auto& [key, column] : pairs) {
    if (!keys.count(key)) {
      std::ostringstream s;
      s << where << ": '" << key << "' is not a log key; a log of " << joints
        << " joints has t, q1..q" << joints << ", qd1..qd" << joints << " (optional) and tau1..tau" << joints;
      throw Error(s.str());
    }
    if (out.count(key)) throw Error(where + ": '" + key + "' is given twice");
    if (used.count(column))
      throw Error(where + ": column '" + column + "' is given for both '" + used[column] + "' and '" + key + "'");
    out[key] = column;
    used[column] = key;
  }
  return out;
}

namespace {

struct TimeUnit {
  const char* name;
  const char* words;
  double scale;  // s per unit
};
constexpr std::array<TimeUnit, 4> kTimeUnits{{{"s", "seconds", 1.0},
                                              {"ms", "milliseconds", 1e-3},
                                              {"us", "microseconds", 1e-6},
                                              {"ns", "nanoseconds", 1e-9}}};

}  // namespace

std::string time_unit_hint(double raw_step, double given, double lowest_rate, double highest_rate) {
  const auto given_unit =
      std::find_if(kTimeUnits.begin(), kTimeUnits.end(), [&](const TimeUnit& u) { return u.scale == given; });
  std::string out;
  for (const TimeUnit& u : kTimeUnits) {
    const double rate = 1.0 / (raw_step * u.scale);
    constexpr double kHair = 1e-9;  // the bounds hold with rounding
    if (u.scale == given || !(rate >= lowest_rate * (1.0 - kHair) && rate <= highest_rate * (1.0 + kHair))) continue;
    std::ostringstream s;
    s.precision(3);
    s << (out.empty() ? "" : "; or, ") << "if the time column is in " << u.words << " (a log at ";
    if (rate >= 10.0) s << std::lround(rate);
    else s << rate;
    s << " Hz), ";
    if (u.scale == 1.0 && given_unit != kTimeUnits.end()) s << "leave t=" << given_unit->name << " out";
    else s << "give --units t=" << u.name;
    out += s.str();
  }
  return out;
}

void parse_log_units(const std::string& text, JointLogFormat& f) {
  std::map<std::string, std::string> given;  // quantity → its item, to catch one given twice
  for (const std::string& item : split_csv_line(text)) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    const std::string key = trim(item.substr(0, eq)), unit = eq == std::string::npos ? "" : trim(item.substr(eq + 1));
    auto bad = [&](const char* allowed) {
      throw Error("--units " + key + "=" + unit + ": " + key + " takes " + allowed);
    };
    if (eq == std::string::npos) throw Error("--units '" + item + "': expected quantity=unit (e.g. q=deg)");
    if (given.count(key))
      throw Error("--units: " + key + " is given twice ('" + given[key] + "' and '" + trim(item) + "'); give it once");
    given[key] = trim(item);
    if (key == "t") {
      const auto it = std::find_if(kTimeUnits.begin(), kTimeUnits.end(), [&](const TimeUnit& u) { return unit == u.name; });
      if (it == kTimeUnits.end()) bad("s, ms, us or ns");
      f.time_scale = it->scale;
    } else if (key == "q") {
      if (unit == "rad") f.angle_scale = 1.0;
      else if (unit == "deg") f.angle_scale = kPi / 180.0;
      else bad("rad or deg (prismatic joints: d=m or d=mm)");
    } else if (key == "qd") {
      if (unit == "rad/s") f.angular_velocity_scale = 1.0;
      else if (unit == "deg/s") f.angular_velocity_scale = kPi / 180.0;
      else bad("rad/s or deg/s (prismatic joints: d=m or d=mm, for m/s or mm/s)");
    } else if (key == "d") {
      if (unit == "m") f.length_scale = 1.0;
      else if (unit == "mm") f.length_scale = 1e-3;
      else bad("m or mm (for prismatic positions, and m/s or mm/s for their velocities)");
    } else if (key == "tau") {
      if (unit == "Nm" || unit == "N") f.currents = false;
      else if (unit == "A") f.currents = true;
      else bad("Nm (N for a prismatic joint) or A (motor currents, with identification.torque_constants)");
    } else {
      throw Error("--units: '" + key + "' is not a quantity; the quantities are t, q, qd, d and tau");
    }
  }
}

namespace {

// The velocity checks' windows (±kRateHalfWindow seconds, at most kRateMostRows rows: 10 ms
// at 10 kHz) and the least span of a joint they check [rad or m].
constexpr double kRateHalfWindow = 0.01, kRateLeastSpan = 0.05;
constexpr std::size_t kRateMostRows = 100;

// The log's median step [s] (at least 2 samples): its sampling step, which neither a gap nor
// jitter moves.
double median_step(const JointLog& log) {
  std::vector<double> steps(log.size() - 1);
  for (std::size_t k = 0; k + 1 < log.size(); ++k) steps[k] = log.t[k + 1] - log.t[k];
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
  return steps[steps.size() / 2];
}

// The windows of the velocity checks' rate of change, ±m rows about row k: m from the
// median step (a mean one shrinks with a long gap), and a window whole when it spans no gap
// (at most kWholeSpan times 2m median steps: a gap's position step is not a rate).
struct RateWindows {
  std::size_t m = 1;
  double median_step = 0.0;
  static constexpr double kWholeSpan = 1.5;
  bool whole(const JointLog& log, std::size_t k) const {
    return log.t[k + m] - log.t[k - m] <= kWholeSpan * 2.0 * static_cast<double>(m) * median_step;
  }
};

RateWindows rate_windows(const JointLog& log, double half_window, std::size_t most_rows) {
  RateWindows w;
  w.median_step = median_step(log);
  w.m = std::clamp<std::size_t>(static_cast<std::size_t>(std::lround(half_window / w.median_step)), 1, most_rows);
  return w;
}

// A velocity column read in another unit than its position's (deg/s as rad/s: 57.3×; mm/s
// as m/s: 1000×) is caught here: per joint that moves, the mean |q̇| of the log against the
// mean |Δq / Δt| over ±kRateHalfWindow seconds (at least one row, at most kRateMostRows, so that a
// time read in too small a unit still spans a short window; it averages the encoder noise
// down, and a short gap inside it only lowers the rate a little). A ratio outside
// [1/kBand, kBand] is an error: wide enough for noise, filtering and coarse sampling, far
// narrower than the confusions. Joints whose position spans less than kRateLeastSpan,
// or whose rate is 0, are skipped.
void check_velocity_units(const JointLog& log, const std::vector<bool>& prismatic,
                          const std::vector<std::string>& q_names, const std::vector<std::string>& qd_names) {
  constexpr double kBand = 8.0;
  if (log.size() < 3) return;
  const RateWindows w = rate_windows(log, kRateHalfWindow, kRateMostRows);
  const std::size_t m = w.m;
  if (log.size() <= 2 * m) return;
  for (Eigen::Index i = 0; i < log.q.cols(); ++i) {
    if (log.q.col(i).maxCoeff() - log.q.col(i).minCoeff() < kRateLeastSpan) continue;
    double rate = 0.0, logged = 0.0;
    for (std::size_t k = m; k + m < log.size(); ++k) {
      if (!w.whole(log, k)) continue;
      const Eigen::Index a = static_cast<Eigen::Index>(k - m), b = static_cast<Eigen::Index>(k + m);
      rate += std::abs(log.q(b, i) - log.q(a, i)) / (log.t[k + m] - log.t[k - m]);
      logged += std::abs(log.qd(static_cast<Eigen::Index>(k), i));
    }
    if (!(rate > 0.0) || !std::isfinite(rate)) continue;
    const double ratio = logged / rate;
    if (logged == 0.0) {
      const std::size_t c = static_cast<std::size_t>(i);
      throw Error(log.source + ": column '" + qd_names[c] + "' (qd" + std::to_string(i + 1) +
                  ") is 0 on every row while column '" + q_names[c] + "' (q" + std::to_string(i + 1) +
                  ") moves: a velocity that was not recorded? Leave the velocity columns out (identify "
                  "differentiates q)");
    }
    if (!(ratio >= 1.0 / kBand && ratio <= kBand)) {
      const std::size_t c = static_cast<std::size_t>(i);
      std::ostringstream s;
      s.precision(3);
      s << log.source << ": column '" << qd_names[c] << "' (qd" << i + 1 << ") is on average " << ratio
        << " times the rate of change of column '" << q_names[c] << "' (q" << i + 1 << "): ";
      if (prismatic[c])
        s << "a prismatic joint's velocities are in the unit of d per second (--units d=m or d=mm scales "
             "both); leave the velocity columns out if they are in another unit";
      else
        s << "the velocities are in another unit than --units says (qd is q's unit per second unless "
             "given); give it with --units qd=rad/s or qd=deg/s, or leave the velocity columns out";
      // About 10^3, 10^6 or 10^9 either way: the time column's unit, more likely than the
      // velocities'. The file's t is then time_scale / ratio seconds per unit (within 2×),
      // which samples the log at ratio / (its median step as read) (a gap would shorten the mean).
      const double step = median_step(log), true_rate = ratio / step;
      const std::string hint = time_unit_hint(step / log.time_scale, log.time_scale,
                                              std::max(0.5 * true_rate, kLeastPlausibleRate),
                                              std::min(2.0 * true_rate, kMostPlausibleRate));
      if (!hint.empty()) s << "; or, " << hint;
      throw Error(s.str());
    }
  }
}

// A velocity column against the wrong sign or the wrong joint (check_velocity_units sees
// only magnitudes): per pair of joints that move (span at least kRateLeastSpan) the correlation
// of the logged q̇_i with the rate of change of q_j over ±kRateHalfWindow (as there). Below
// kOpposite for i = j: the sign is the opposite (an encoder or drive direction); below
// kOwnLeast for i = j while above kOtherMost for (i, j) and for (j, i), j ≠ i: two columns
// swapped. Both ways, because a slow joint's rate is noisy: its own correlation is low, and
// its clean velocity may follow another joint moving in phase, but that joint's velocity
// does not follow its noisy rate.
void check_velocity_directions(const JointLog& log, const std::vector<std::string>& q_names,
                               const std::vector<std::string>& qd_names) {
  constexpr double kOpposite = -0.5, kOwnLeast = 0.5, kOtherMost = 0.9;
  const Eigen::Index n = log.q.cols();
  if (log.size() < 3) return;
  const RateWindows w = rate_windows(log, kRateHalfWindow, kRateMostRows);
  const std::size_t m = w.m;
  if (log.size() <= 2 * m) return;
  std::vector<bool> moves(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
    moves[static_cast<std::size_t>(i)] = log.q.col(i).maxCoeff() - log.q.col(i).minCoeff() >= kRateLeastSpan;
  Eigen::MatrixXd cross = Eigen::MatrixXd::Zero(n, n);  // Σ q̇_i r_j
  Eigen::VectorXd qd2 = Eigen::VectorXd::Zero(n), r2 = Eigen::VectorXd::Zero(n), r(n);
  for (std::size_t k = m; k + m < log.size(); ++k) {
    if (!w.whole(log, k)) continue;
    if ((k & 0xFFFF) == 0) throw_if_stop_requested(log.source + ": checking the velocities");
    const Eigen::Index a = static_cast<Eigen::Index>(k - m), b = static_cast<Eigen::Index>(k + m);
    const Eigen::Index c = static_cast<Eigen::Index>(k);
    r = (log.q.row(b) - log.q.row(a)).transpose() / (log.t[k + m] - log.t[k - m]);
    cross.noalias() += log.qd.row(c).transpose() * r.transpose();
    qd2 += log.qd.row(c).transpose().cwiseAbs2();
    r2 += r.cwiseAbs2();
  }
  const auto rho = [&](Eigen::Index i, Eigen::Index j) { return cross(i, j) / std::sqrt(qd2(i) * r2(j)); };
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::size_t ci = static_cast<std::size_t>(i);
    if (!moves[ci] || !(qd2(i) > 0.0)) continue;
    const double own = rho(i, i);
    std::ostringstream s;
    s.precision(3);
    s << log.source << ": column '" << qd_names[ci] << "' (qd" << i + 1 << ")";
    if (own < kOpposite) {
      s << " runs against the rate of change of column '" << q_names[ci] << "' (q" << i + 1 << "): their correlation is "
        << own << ", the velocity's sign the opposite of the position's (an encoder or drive direction); negate one "
        << "of the columns, or leave the velocity columns out";
      throw Error(s.str());
    }
    if (own >= kOwnLeast) continue;
    for (Eigen::Index j = 0; j < n; ++j) {
      const std::size_t cj = static_cast<std::size_t>(j);
      if (j == i || !moves[cj] || !(qd2(j) > 0.0) || !(rho(i, j) > kOtherMost && rho(j, i) > kOtherMost)) continue;
      s << " follows the rate of change of column '" << q_names[cj] << "' (q" << j + 1 << ", correlation " << rho(i, j)
        << ") rather than that of '" << q_names[ci] << "' (q" << i + 1 << ", " << own
        << "), and '" << qd_names[cj] << "' (qd" << j + 1 << ") that of '" << q_names[ci] << "' (correlation "
        << rho(j, i) << "): are the velocity columns in another joint order? Map them with --columns qd" << i + 1
        << "=NAME, or "
        << "leave the velocity columns out";
      throw Error(s.str());
    }
  }
}

// Positions far beyond the joint limits and torques far above the effort limits: most
// likely a unit (JointLogFormat's lower, upper, effort; the first such row is reported).
void check_plausible_values(const JointLog& log, const JointLogFormat& f, const std::vector<bool>& prismatic,
                            const std::vector<std::string>& q_names, const std::vector<std::string>& tau_names) {
  const Eigen::Index n = log.q.cols();
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::size_t c = static_cast<std::size_t>(i);
    const bool linear = prismatic[c];
    const char* unit = linear ? "m" : "rad";
    // Limits without width are not checked (a URDF <limit> without lower and upper reads as [0, 0]).
    if (c < f.lower.size() && c < f.upper.size() && std::isfinite(f.lower[c]) && std::isfinite(f.upper[c]) &&
        f.upper[c] > f.lower[c]) {
      const double slack = std::max(kLimitSlack * (f.upper[c] - f.lower[c]), linear ? kLimitSlackLinear : kLimitSlackAngle);
      for (Eigen::Index k = 0; k < log.q.rows(); ++k) {
        const double v = log.q(k, i);
        if (v >= f.lower[c] - slack && v <= f.upper[c] + slack) continue;
        std::ostringstream s;
        s << log.source << ":" << log.rows[static_cast<std::size_t>(k)] << ": column '" << q_names[c] << "' (q" << i + 1
          << "): " << v << " " << unit << " is beyond joint " << i + 1 << "'s limits [" << f.lower[c] << ", "
          << f.upper[c] << "] " << unit << " by more than " << slack << " " << unit
          << ": check the robot file's limits and the log's zero";
        const bool si = linear ? f.length_scale == 1.0 : f.angle_scale == 1.0;
        if (si) s << (linear ? ", or are the positions in mm? (--units d=mm)" : ", or are the positions in degrees? (--units q=deg)");
        throw Error(s.str());
      }
    }
    if (c < f.effort.size() && std::isfinite(f.effort[c]) && f.effort[c] > 0.0) {
      const double most = kEffortSlack * f.effort[c];
      for (Eigen::Index k = 0; k < log.tau.rows(); ++k) {
        const double v = log.tau(k, i);
        if (std::abs(v) <= most) continue;
        std::ostringstream s;
        s << log.source << ":" << log.rows[static_cast<std::size_t>(k)] << ": column '" << tau_names[c] << "' (tau"
          << i + 1 << "): " << v << (linear ? " N" : " N m") << " is above " << kEffortSlack << " times joint " << i + 1
          << "'s effort limit " << f.effort[c] << (linear ? " N" : " N m") << ": "
          << (f.currents ? "check identification.torque_constants and the gear ratios (--units tau=A)"
                         : "torques in another unit (N m is expected), or motor currents (--units tau=A)?");
        throw Error(s.str());
      }
    }
  }
}

}  // namespace

JointLog load_joint_log(const std::string& path, const std::vector<bool>& prismatic, const JointLogFormat& f) {
  const int n = static_cast<int>(prismatic.size());
  check_input_file(path, "data file", kMaxDataFileBytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the data file");
  std::string line;
  if (!std::getline(in, line)) throw Error(path + ": the data file is empty");
  if (line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
  if (line.find('\0') != std::string::npos) throw Error(path + ": not a text CSV file");
  const std::vector<std::string> header = split_csv_line(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (col.count(header[i]))
      throw Error(path + ":1: column '" + header[i] + "' appears twice (columns " + std::to_string(col[header[i]] + 1) +
                  " and " + std::to_string(i + 1) + ")");
    col[header[i]] = i;
  }
  auto name_of = [&](const std::string& key) {
    const auto it = f.columns.find(key);
    return it == f.columns.end() ? key : it->second;
  };
  auto require = [&](const std::string& key) {
    const std::string name = name_of(key);
    if (!col.count(name)) {
      std::ostringstream s;
      s << path << ":1: no column '" << name << "' for " << key << " (the header has:";
      for (const std::string& h : header) s << " " << h;
      s << "); map it with --columns " << key << "=NAME";
      if (header.size() == 1 && header[0].find_first_of(";\t") != std::string::npos)
        s << ". The header is one column: its names seem separated by "
          << (header[0].find(';') != std::string::npos ? "semicolons" : "tabs")
          << ", and a log's columns are separated by commas (with a dot for the decimals)";
      throw Error(s.str());
    }
    return col[name];
  };
  const std::size_t ct = require("t");
  std::vector<std::size_t> cq(n), ctau(n), cqd(n);
  int velocities = 0;
  for (int i = 0; i < n; ++i) {
    cq[i] = require("q" + std::to_string(i + 1));
    ctau[i] = require("tau" + std::to_string(i + 1));
    velocities += col.count(name_of("qd" + std::to_string(i + 1))) ? 1 : 0;
  }
  if (velocities != 0 && velocities != n)
    throw Error(path + ":1: " + std::to_string(velocities) + " of the " + std::to_string(n) +
                " velocity columns qd1..qd" + std::to_string(n) + " are there: give all of them or none");
  const bool has_qd = velocities == n;
  if (has_qd)
    for (int i = 0; i < n; ++i) cqd[i] = col[name_of("qd" + std::to_string(i + 1))];
  {  // one column read for two keys: a mapped key's column is another key's default name
    std::map<std::size_t, std::string> reader;  // column → key
    const auto claim = [&](const std::string& key, std::size_t c) {
      const auto [it, fresh] = reader.emplace(c, key);
      if (fresh) return;
      const auto how = [&](const std::string& k) {
        return f.columns.count(k) ? "--columns " + k + "=" + header[c] : k + "'s default column";
      };
      throw Error(path + ":1: column '" + header[c] + "' would be read for both " + it->second + " (" +
                  how(it->second) + ") and " + key + " (" + how(key) + "); map each to its own column with --columns");
    };
    claim("t", ct);
    for (int i = 0; i < n; ++i) {
      const std::string j = std::to_string(i + 1);
      claim("q" + j, cq[i]);
      if (has_qd) claim("qd" + j, cqd[i]);
      claim("tau" + j, ctau[i]);
    }
  }
  if (f.columns.empty())  // a log of a robot with more joints, by the default names
    for (const char* quantity : {"q", "qd", "tau"}) {
      const std::string extra = quantity + std::to_string(n + 1);
      if (col.count(extra))
        throw Error(path + ":1: the log has a column '" + extra + "', and this robot has " + std::to_string(n) +
                    " joints (" + quantity + "1.." + quantity + std::to_string(n) +
                    "): a log of another robot? To read the first joints of a larger log (a gripper's "
                    "columns beside an arm's), give the columns with --columns (any map, e.g. --columns t=t)");
    }
  if (f.length_scale != 1.0 && std::find(prismatic.begin(), prismatic.end(), true) == prismatic.end())
    throw Error(path + ": --units d=mm scales prismatic joints, and this robot has none (its joints are revolute: "
                "q=rad or q=deg); leave d= out");
  if (f.currents && (static_cast<int>(f.torque_constants.size()) != n || static_cast<int>(f.gear_ratios.size()) != n))
    throw Error(path + ": --units tau=A needs a torque constant per joint (identification.torque_constants, " +
                std::to_string(n) + " values) and the robot's gear ratios");

  std::vector<double> t;
  std::vector<std::vector<double>> q, qd, tau;
  std::vector<std::size_t> rows;
  std::string previous_time;  // the time cell of the last sample, as written
  std::size_t row = 1;
  std::vector<double> vq(n), vqd(n), vtau(n);
  const double velocity_scale = f.angular_velocity_scale > 0.0 ? f.angular_velocity_scale : f.angle_scale;
  while (std::getline(in, line)) {
    if ((row & 0xFFF) == 0xFFF) throw_if_stop_requested(path + ": reading the log");  // a big log takes seconds
    ++row;
    if (trim(line).empty()) continue;
    if (t.size() >= kMaxLogRows) {
      std::ostringstream s;
      s << path << ":" << row << ": more than " << kMaxLogRows << " samples, the limit of a log (one hour at 1 kHz)";
      throw Error(s.str());
    }
    const std::vector<std::string> cells = split_csv_line(line);
    if (cells.size() != header.size()) {
      std::ostringstream s;
      s << path << ":" << row << ": " << cells.size() << " columns, the header has " << header.size();
      throw Error(s.str());
    }
    auto value = [&](std::size_t c) {
      const std::string& text = cells[c];
      double v = 0.0;
      if (!parse_finite_cell(text, &v)) {
        std::ostringstream s;
        s << path << ":" << row << ": column '" << header[c] << "' = '" << text << "': expected a finite number";
        throw Error(s.str());
      }
      return v;
    };
    const double time = value(ct) * f.time_scale;
    if (!t.empty() && !(time > t.back())) {
      std::ostringstream s;
      s << path << ":" << row << ": column '" << header[ct] << "' = " << cells[ct] << ": time must increase (row "
        << rows.back() << " before it has " << previous_time << ")";
      throw Error(s.str());
    }
    for (int i = 0; i < n; ++i) {
      const bool linear = prismatic[static_cast<std::size_t>(i)];
      vq[i] = value(cq[i]) * (linear ? f.length_scale : f.angle_scale);
      if (has_qd) vqd[i] = value(cqd[i]) * (linear ? f.length_scale : velocity_scale);
      vtau[i] = value(ctau[i]);
      if (f.currents) vtau[i] *= f.torque_constants[static_cast<std::size_t>(i)] * f.gear_ratios[static_cast<std::size_t>(i)];
    }
    t.push_back(time);
    q.push_back(vq);
    if (has_qd) qd.push_back(vqd);
    tau.push_back(vtau);
    rows.push_back(row);
    previous_time = cells[ct];
  }
  if (t.size() < 2) throw Error(path + ": " + std::to_string(t.size()) + " samples; a log needs at least 2 rows of data");
  JointLog log;
  log.source = path;
  log.time_scale = f.time_scale;
  log.t = std::move(t);
  log.rows = std::move(rows);
  const Eigen::Index m = static_cast<Eigen::Index>(log.t.size());
  auto fill = [&](Eigen::MatrixXd& M, const std::vector<std::vector<double>>& v) {
    M.resize(m, n);
    for (Eigen::Index k = 0; k < m; ++k)
      for (int i = 0; i < n; ++i) M(k, i) = v[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)];
  };
  fill(log.q, q);
  fill(log.tau, tau);
  std::vector<std::string> q_names, tau_names;
  for (int i = 0; i < n; ++i) q_names.push_back(header[cq[static_cast<std::size_t>(i)]]);
  for (int i = 0; i < n; ++i) tau_names.push_back(header[ctau[static_cast<std::size_t>(i)]]);
  check_plausible_values(log, f, prismatic, q_names, tau_names);
  identification_detail::check_position_jumps(
      log.source, log.t, log.rows, log.q, prismatic, q_names,
      "remove the rows, unwrap the column, or leave a time gap there to split the log");
  if (has_qd) {
    fill(log.qd, qd);
    std::vector<std::string> qd_names;
    for (int i = 0; i < n; ++i) qd_names.push_back(header[cqd[static_cast<std::size_t>(i)]]);
    check_velocity_units(log, prismatic, q_names, qd_names);
    check_velocity_directions(log, q_names, qd_names);
  }
  return log;
}

std::vector<JointLogSegment> uniform_segments(const JointLog& log, double t_begin, double t_end,
                                              JointLogLayout* layout, double bridge) {
  JointLogLayout info;
  const double h = median_step(log);
  info.step = h;
  const int n = static_cast<int>(log.q.cols());
  std::vector<JointLogSegment> out;
  std::size_t k = 0;
  while (k < log.size() && log.t[k] < t_begin) ++k;
  while (k < log.size() && log.t[k] < t_end) {
    std::size_t e = k + 1;  // one past the segment's last sample
    while (e < log.size() && log.t[e] < t_end &&
           (log.t[e] - log.t[e - 1] <= kGapFactor * h || log.t[e] - log.t[e - 1] <= bridge))
      ++e;
    if (e < log.size() && log.t[e] < t_end) {
      ++info.gaps;
      info.longest_gap = std::max(info.longest_gap, log.t[e] - log.t[e - 1]);
    }
    JointLogSegment s;
    s.t0 = log.t[k];
    s.step = h;
    s.first_row = log.rows[k];
    const std::size_t m = static_cast<std::size_t>(std::floor((log.t[e - 1] - s.t0) / h + 1e-9)) + 1;
    s.q.resize(static_cast<Eigen::Index>(m), n);
    s.tau.resize(s.q.rows(), n);
    if (log.has_velocity()) s.qd.resize(s.q.rows(), n);
    s.sample_t.assign(log.t.begin() + static_cast<std::ptrdiff_t>(k), log.t.begin() + static_cast<std::ptrdiff_t>(e));
    s.sample_tau = log.tau.middleRows(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(e - k));
    std::size_t j = k;  // the sample at or before the grid time
    for (std::size_t g = 0; g < m; ++g) {
      const double tg = s.t0 + static_cast<double>(g) * h;
      while (j + 1 < e && log.t[j + 1] <= tg + 1e-6 * h) ++j;  // a sample a hair after the grid time is on it
      const Eigen::Index r = static_cast<Eigen::Index>(g);
      const auto row = static_cast<Eigen::Index>(j);
      const double off = tg - log.t[j];
      info.max_jitter = std::max(info.max_jitter, std::abs(off) / h);
      if (off <= 1e-6 * h || j + 1 >= e) {
        s.q.row(r) = log.q.row(row);
        s.tau.row(r) = log.tau.row(row);
        if (log.has_velocity()) s.qd.row(r) = log.qd.row(row);
      } else {
        info.resampled = true;
        const double w = off / (log.t[j + 1] - log.t[j]);
        s.q.row(r) = (1.0 - w) * log.q.row(row) + w * log.q.row(row + 1);
        s.tau.row(r) = (1.0 - w) * log.tau.row(row) + w * log.tau.row(row + 1);
        if (log.has_velocity()) s.qd.row(r) = (1.0 - w) * log.qd.row(row) + w * log.qd.row(row + 1);
      }
    }
    out.push_back(std::move(s));
    k = e;
  }
  if (layout) *layout = info;
  return out;
}

double recorded_time_split(const JointLog& log, double share) {
  const std::size_t n = log.size();
  const double whole = (1.0 - share) * (log.t.back() - log.t.front());
  if (n < 2) return log.t.front() + whole;
  // A pause: a gap (uniform_segments') longer than the spectrum bridges. A few missing
  // samples count as recorded time, so that they do not move the split (nor, through the
  // fitted part's length, the cutoff chosen from its spectrum).
  const double limit = std::max(kGapFactor * median_step(log), kSpectrumBridge);
  double recorded = 0.0;
  bool pauses = false;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double h = log.t[k + 1] - log.t[k];
    if (h > limit) pauses = true;
    else recorded += h;
  }
  if (!pauses) return log.t.front() + whole;
  const double before = (1.0 - share) * recorded;
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double h = log.t[k + 1] - log.t[k];
    if (h > limit) continue;
    if (sum + h >= before) return log.t[k] + (before - sum);
    sum += h;
  }
  return log.t.back();
}

int savitzky_golay_half_window(double step, double cutoff) {
  constexpr double kDegree = 4.0;
  const double nyquist_fraction = cutoff * 2.0 * step;  // f_c / (f_s / 2)
  const double m = ((kDegree + 1.0) / nyquist_fraction + 4.6) / 3.2;
  return std::max(3, static_cast<int>(std::ceil(m)));
}

std::size_t derivative_trim(DerivativeMethod method, double step, double cutoff) {
  if (method == DerivativeMethod::kSavitzkyGolay) return static_cast<std::size_t>(savitzky_golay_half_window(step, cutoff));
  return static_cast<std::size_t>(std::ceil(2.0 / (cutoff * step)));  // 2 / cutoff seconds, as the generated logs
}

namespace {

// differentiate on the segment's grid (the grid's τ).
DifferentiatedSegment differentiate_on_grid(const JointLogSegment& seg, DerivativeMethod method, double cutoff) {
  DifferentiatedSegment out;
  const std::size_t n = seg.size(), trim_n = derivative_trim(method, seg.step, cutoff);
  const Eigen::Index joints = seg.q.cols();
  if (n <= 2 * trim_n + 2) return out;
  const double h = seg.step;
  const Eigen::Index m = static_cast<Eigen::Index>(n - 2 * trim_n), b = static_cast<Eigen::Index>(trim_n);
  out.q.resize(m, joints);
  out.qd.resize(m, joints);
  out.qdd.resize(m, joints);
  out.tau = seg.tau.middleRows(b, m);
  out.t.resize(static_cast<std::size_t>(m));
  for (Eigen::Index k = 0; k < m; ++k) out.t[static_cast<std::size_t>(k)] = seg.t0 + static_cast<double>(b + k) * h;
  const bool logged_qd = seg.qd.size() > 0;
  if (method == DerivativeMethod::kFilter) {
    const double rate = 1.0 / h;
    std::vector<double> ch(n);
    auto lowpass = [&](const Eigen::MatrixXd& M, Eigen::Index i) {
      for (std::size_t k = 0; k < n; ++k) ch[k] = M(static_cast<Eigen::Index>(k), i);
      return zero_phase_lowpass(ch, cutoff, rate);
    };
    for (Eigen::Index i = 0; i < joints; ++i) {
      const std::vector<double> fq = lowpass(seg.q, i);
      const std::vector<double> fv = logged_qd ? lowpass(seg.qd, i) : std::vector<double>{};
      for (Eigen::Index k = 0; k < m; ++k) {
        const std::size_t c = static_cast<std::size_t>(b + k);
        out.q(k, i) = fq[c];
        if (logged_qd) {
          out.qd(k, i) = fv[c];
          out.qdd(k, i) = (fv[c + 1] - fv[c - 1]) / (2.0 * h);
        } else {
          out.qd(k, i) = (fq[c + 1] - fq[c - 1]) / (2.0 * h);
          out.qdd(k, i) = (fq[c + 1] - 2.0 * fq[c] + fq[c - 1]) / (h * h);
        }
      }
    }
    return out;
  }
  // Savitzky–Golay: the least-squares polynomial of degree 4 over offsets −w..w (in steps);
  // row d of (AᵀA)⁻¹Aᵀ gives its d-th coefficient, so the value is row 0, the first
  // derivative row 1 / h and the second 2 · row 2 / h².
  const int w = static_cast<int>(trim_n), degree = 4;
  Eigen::MatrixXd A(2 * w + 1, degree + 1);
  for (int j = -w; j <= w; ++j)
    for (int d = 0; d <= degree; ++d) A(j + w, d) = std::pow(static_cast<double>(j), d);
  const Eigen::MatrixXd C = A.colPivHouseholderQr().solve(Eigen::MatrixXd::Identity(2 * w + 1, 2 * w + 1));
  for (Eigen::Index k = 0; k < m; ++k) {
    const auto window_q = seg.q.middleRows(k, 2 * w + 1);
    out.q.row(k) = C.row(0) * window_q;
    if (logged_qd) {
      const auto window_v = seg.qd.middleRows(k, 2 * w + 1);
      out.qd.row(k) = C.row(0) * window_v;
      out.qdd.row(k) = C.row(1) * window_v / h;
    } else {
      out.qd.row(k) = C.row(1) * window_q / h;
      out.qdd.row(k) = 2.0 * C.row(2) * window_q / (h * h);
    }
  }
  return out;
}

// The grid result `g` at the log's own sample times inside its range (linear interpolation
// of q, q̇, q̈; a sample within 1e-6 steps of a grid time takes that row), τ as measured.
DifferentiatedSegment at_sample_times(const DifferentiatedSegment& g, const JointLogSegment& seg) {
  DifferentiatedSegment out;
  if (g.size() == 0) return out;
  const double h = seg.step, first = g.t.front(), last = g.t.back();
  const Eigen::Index joints = g.q.cols();
  std::vector<std::size_t> inside;
  for (std::size_t k = 0; k < seg.sample_t.size(); ++k)
    if (seg.sample_t[k] >= first - 1e-6 * h && seg.sample_t[k] <= last + 1e-6 * h) inside.push_back(k);
  const Eigen::Index m = static_cast<Eigen::Index>(inside.size());
  out.t.resize(inside.size());
  out.q.resize(m, joints);
  out.qd.resize(m, joints);
  out.qdd.resize(m, joints);
  out.tau.resize(m, joints);
  const Eigen::Index last_row = static_cast<Eigen::Index>(g.size()) - 1;
  for (Eigen::Index r = 0; r < m; ++r) {
    const std::size_t k = inside[static_cast<std::size_t>(r)];
    const double x = (seg.sample_t[k] - first) / h;
    Eigen::Index a = std::clamp<Eigen::Index>(static_cast<Eigen::Index>(std::floor(x)), 0, last_row);
    double w = x - static_cast<double>(a);
    if (w <= 1e-6) w = 0.0;
    else if (w >= 1.0 - 1e-6) ++a, w = 0.0;
    a = std::min(a, last_row);
    const Eigen::Index b = std::min(a + 1, last_row);
    out.t[static_cast<std::size_t>(r)] = seg.sample_t[k];
    out.q.row(r) = (1.0 - w) * g.q.row(a) + w * g.q.row(b);
    out.qd.row(r) = (1.0 - w) * g.qd.row(a) + w * g.qd.row(b);
    out.qdd.row(r) = (1.0 - w) * g.qdd.row(a) + w * g.qdd.row(b);
    out.tau.row(r) = seg.sample_tau.row(static_cast<Eigen::Index>(k));
  }
  return out;
}

}  // namespace

DifferentiatedSegment differentiate(const JointLogSegment& seg, DerivativeMethod method, double cutoff) {
  DifferentiatedSegment grid = differentiate_on_grid(seg, method, cutoff);
  return seg.sample_t.empty() ? grid : at_sample_times(grid, seg);
}

double cutoff_for_bandwidth(double bandwidth, double step) {
  return std::clamp(10.0 * bandwidth, 1.0, std::max(1.0, 0.2 / step));
}

namespace {

std::size_t five_smooth_at_least(std::size_t n) {
  for (std::size_t m = n;; ++m) {
    std::size_t r = m;
    for (std::size_t p : {2, 3, 5})
      while (r % p == 0) r /= p;
    if (r == 1) return m;
  }
}

}  // namespace

double cutoff_from_spectrum(const JointLogSegment& seg) {
  const std::size_t n = seg.size();
  const double h = seg.step;
  if (n < 16) return 0.2 / h;
  // The FFT's length: the first 2^a 3^b 5^c from n on, zeros after the detrended positions
  // (which end at 0, so the padding adds no jump). Eigen's FFT (kissfft) of a length with a
  // large prime factor p costs n p: a 600 s log at 1 kHz sat here for over ten minutes
  // (BENCHMARKS.md, BM_LogCutoff).
  const std::size_t m = five_smooth_at_least(n);
  Eigen::FFT<double> fft;
  std::vector<double> power(m / 2 + 1, 0.0), x(m, 0.0);
  std::vector<std::complex<double>> X;
  for (Eigen::Index i = 0; i < seg.q.cols(); ++i) {
    // Detrend (the line through the ends) so that the jump of the periodic extension does
    // not spread power over every frequency.
    const double a = seg.q(0, i), slope = (seg.q(static_cast<Eigen::Index>(n - 1), i) - a) / static_cast<double>(n - 1);
    for (std::size_t k = 0; k < n; ++k) x[k] = seg.q(static_cast<Eigen::Index>(k), i) - a - slope * static_cast<double>(k);
    fft.fwd(X, x);
    for (std::size_t k = 1; k < power.size(); ++k) power[k] += std::norm(X[k]);
  }
  double total = 0.0;
  for (double p : power) total += p;
  if (!(total > 0.0)) return 0.2 / h;
  double sum = 0.0;
  std::size_t k99 = power.size() - 1;
  for (std::size_t k = 1; k < power.size(); ++k) {
    sum += power[k];
    if (sum >= 0.999 * total) {
      k99 = k;
      break;
    }
  }
  const double f99 = static_cast<double>(k99) / (static_cast<double>(m) * h);
  return cutoff_for_bandwidth(f99, h);
}

}  // namespace robotune
