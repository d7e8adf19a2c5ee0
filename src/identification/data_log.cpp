#include "robotune/types.hpp"
#include "robotune/identification/data_log.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "robotune/error.hpp"
#include "identification/position_jumps.hpp"
#include "io/csv_cells.hpp"
#include "robotune/io/csv.hpp"
#include "robotune/io/input_file.hpp"
#include "robotune/io/interrupt.hpp"

namespace robotune {

IdentificationData load_data_csv(const std::string& path, std::size_t min_samples) {
  check_input_file(path, "data file", kMaxDataFileBytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the data file");
  std::string line;
  if (!std::getline(in, line)) throw Error(path + ": the data file is empty");
  if (line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);  // a UTF-8 byte-order mark
  if (line.find('\0') != std::string::npos) throw Error(path + ": not a text CSV file");
  const std::vector<std::string> header = split_csv_line(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (col.count(header[i]))
      throw Error(path + ":1: column '" + header[i] + "' appears twice (columns " +
                  std::to_string(col[header[i]] + 1) + " and " + std::to_string(i + 1) + ")");
    col[header[i]] = i;
  }
  auto require = [&](const std::string& name) {
    if (!col.count(name))
      throw Error(path + ":1: missing column '" + name +
                  "' (a log needs t, q1..q4, tau1..tau4; qd1..qd4, qdd1..qdd4 are optional)");
    return col[name];
  };
  const std::size_t ct = require("t");
  std::size_t cq[4], ctau[4], cqd[4], cqdd[4];
  for (int i = 0; i < 4; ++i) {
    cq[i] = require("q" + std::to_string(i + 1));
    ctau[i] = require("tau" + std::to_string(i + 1));
  }
  int deriv = 0;
  for (int i = 0; i < 4; ++i) {
    deriv += col.count("qd" + std::to_string(i + 1)) + col.count("qdd" + std::to_string(i + 1));
  }
  if (deriv != 0 && deriv != 8)
    throw Error(path + ":1: give all of qd1..qd4 and qdd1..qdd4, or none");
  if (deriv == 8)
    for (int i = 0; i < 4; ++i) {
      cqd[i] = col["qd" + std::to_string(i + 1)];
      cqdd[i] = col["qdd" + std::to_string(i + 1)];
    }
  IdentificationData data;
  data.has_derivatives = deriv == 8;
  std::size_t row = 1;
  std::string previous_time;  // the time cell of the last sample, as written
  std::vector<std::size_t> rows;  // each sample's line in the file
  double first_step = 0.0;
  while (std::getline(in, line)) {
    if ((row & 0xFFF) == 0xFFF) throw_if_stop_requested(path + ": reading the log");  // a big log takes seconds
    ++row;
    if (line.empty() || line == "\r") continue;
    if (data.size() >= kMaxLogRows) {
      std::ostringstream s;
      s << path << ":" << row << ": more than " << kMaxLogRows
        << " samples; the limit of a log is " << kMaxLogRows << " rows (one hour at 1 kHz)";
      throw Error(s.str());
    }
    const std::vector<std::string> cells = split_csv_line(line);
    if (cells.size() != header.size()) {
      std::ostringstream s;
      s << path << ":" << row << ": " << cells.size() << " columns, the header has "
        << header.size();
      throw Error(s.str());
    }
    auto value = [&](std::size_t c) {
      const std::string& text = cells[c];
      double v = 0.0;
      if (!parse_finite_cell(text, &v)) {
        std::ostringstream s;
        s << path << ":" << row << ": column '" << header[c] << "' = '" << text
          << "': expected a finite number";
        throw Error(s.str());
      }
      return v;
    };
    const double t = value(ct);
    if (!data.t.empty() && !(t > data.t.back())) {
      std::ostringstream s;
      s << path << ":" << row << ": column 't' = " << cells[ct]
        << ": time must increase (previous row: " << previous_time << ")";
      throw Error(s.str());
    }
    Vector<double, 4> q, tau, qd, qdd;
    for (int i = 0; i < 4; ++i) {
      q(i) = value(cq[i]);
      tau(i) = value(ctau[i]);
      if (data.has_derivatives) {
        qd(i) = value(cqd[i]);
        qdd(i) = value(cqdd[i]);
      }
    }
    if (!data.has_derivatives && !data.t.empty()) {
      // q̇ and q̈ will be estimated by filtering and central differences: the step must be
      // uniform (to 1e-7 of the first step, inside estimate_derivatives' 1e-6 of the mean)
      // and no shorter than kMinLogStep.
      const double step = t - data.t.back();
      if (data.t.size() == 1) {
        first_step = step;
        if (!(step >= kMinLogStep)) {
          std::ostringstream s;
          s << path << ":" << row << ": column 't' = " << t << ": the time step " << step
            << " s is below the shortest allowed log step of " << kMinLogStep << " s";
          throw Error(s.str());
        }
      } else if (std::abs(step - first_step) > 1e-7 * first_step) {
        std::ostringstream s;
        s << path << ":" << row << ": column 't' = " << t << ": the time step " << step
          << " s differs from the log's step " << first_step
          << " s; a log without qd/qdd columns needs a uniform step (to 1e-7 of it)";
        throw Error(s.str());
      }
    }
    data.t.push_back(t);
    previous_time = cells[ct];
    rows.push_back(row);
    data.q.push_back(q);
    data.tau.push_back(tau);
    if (data.has_derivatives) {
      data.qd.push_back(qd);
      data.qdd.push_back(qdd);
    }
  }
  if (data.size() < min_samples) {
    std::ostringstream s;
    s << path << ": " << data.size() << " samples, too few to identify the parameters (at least "
      << min_samples << " are needed)";
    throw Error(s.str());
  }
  Eigen::MatrixXd positions(static_cast<Eigen::Index>(data.size()), 4);
  for (std::size_t k = 0; k < data.size(); ++k) positions.row(static_cast<Eigen::Index>(k)) = data.q[k].transpose();
  identification_detail::check_position_jumps(
      path, data.t, rows, positions, {false, false, true, false}, {"q1", "q2", "q3", "q4"},
      data.has_derivatives ? "remove the row, unwrap the column, or cut the log there (the SCARA's log is fitted as one piece)"
                           : "unwrap the column, or cut the log there (the SCARA's log is fitted as one piece, on a "
                             "uniform step without qd and qdd columns)");
  return data;
}

void write_data_csv(const std::string& path, const IdentificationData& data) {
  std::vector<std::string> header{"t"};
  for (const auto& c : numbered_columns("q", 4)) header.push_back(c);
  for (const auto& c : numbered_columns("tau", 4)) header.push_back(c);
  if (data.has_derivatives) {
    for (const auto& c : numbered_columns("qd", 4)) header.push_back(c);
    for (const auto& c : numbered_columns("qdd", 4)) header.push_back(c);
  }
  write_csv(path, header, [&](CsvWriter& w) {
    for (std::size_t k = 0; k < data.size(); ++k) {
      w << data.t[k] << data.q[k] << data.tau[k];
      if (data.has_derivatives) w << data.qd[k] << data.qdd[k];
      w.end_row();
    }
  });
}

std::vector<double> zero_phase_lowpass(const std::vector<double>& x, double cutoff,
                                       double rate) {
  const std::size_t n = x.size();
  if (n < 4) return x;
  // Bilinear-transform Butterworth, 2nd order (RBJ cookbook low-pass with Q = 1/√2).
  const double w0 = 2.0 * kPi * std::min(cutoff, 0.45 * rate) / rate;
  const double alpha = std::sin(w0) / std::sqrt(2.0), cw = std::cos(w0);
  const double a0 = 1.0 + alpha;
  const double b0 = (1.0 - cw) / 2.0 / a0, b1 = (1.0 - cw) / a0, b2 = b0;
  const double a1 = -2.0 * cw / a0, a2 = (1.0 - alpha) / a0;
  // Odd reflection padding keeps the ends free of start-up transients.
  const double pad_samples = std::min(static_cast<double>(n - 1), 3.0 * rate / cutoff + 6.0);
  const std::size_t pad = static_cast<std::size_t>(pad_samples);
  std::vector<double> y(n + 2 * pad);
  for (std::size_t i = 0; i < pad; ++i) {
    y[i] = 2.0 * x[0] - x[pad - i];
    y[n + pad + i] = 2.0 * x[n - 1] - x[n - 2 - i];
  }
  for (std::size_t i = 0; i < n; ++i) y[pad + i] = x[i];
  auto run = [&](std::vector<double>& v) {
    double x1 = v[0], x2 = v[0], y1 = v[0], y2 = v[0];  // steady state at the first value
    for (double& s : v) {
      const double out = b0 * s + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
      x2 = x1;
      x1 = s;
      y2 = y1;
      y1 = out;
      s = out;
    }
  };
  run(y);
  std::reverse(y.begin(), y.end());
  run(y);
  std::reverse(y.begin(), y.end());
  return std::vector<double>(y.begin() + static_cast<std::ptrdiff_t>(pad),
                             y.begin() + static_cast<std::ptrdiff_t>(pad + n));
}

void estimate_derivatives(IdentificationData& data, double cutoff) {
  const std::size_t n = data.size();
  if (n < 5) throw Error("estimate_derivatives: at least 5 samples are needed");
  const double h = (data.t.back() - data.t.front()) / static_cast<double>(n - 1);
  for (std::size_t k = 1; k < n; ++k)
    if (std::abs(data.t[k] - data.t[k - 1] - h) > 1e-6 * h)
      throw Error("estimate_derivatives: the time step must be uniform (row " +
                  std::to_string(k + 2) + ")");
  const double rate = 1.0 / h;
  if (!std::isfinite(rate) || !(cutoff > 0.0) || !std::isfinite(cutoff))
    throw Error("estimate_derivatives: the time step and the filter cutoff must be finite and > 0");
  std::vector<double> ch(n);
  data.qd.assign(n, Vector<double, 4>::Zero());
  data.qdd.assign(n, Vector<double, 4>::Zero());
  for (int i = 0; i < 4; ++i) {
    for (std::size_t k = 0; k < n; ++k) ch[k] = data.q[k](i);
    const std::vector<double> f = zero_phase_lowpass(ch, cutoff, rate);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t a = k == 0 ? 0 : k - 1, b = k + 1 == n ? n - 1 : k + 1;
      data.qd[k](i) = (f[b] - f[a]) / (h * static_cast<double>(b - a));
      const std::size_t c = k == 0 ? 1 : (k + 1 == n ? n - 2 : k);
      data.qdd[k](i) = (f[c + 1] - 2.0 * f[c] + f[c - 1]) / (h * h);
      data.q[k](i) = f[k];
    }
    for (std::size_t k = 0; k < n; ++k) ch[k] = data.tau[k](i);
    const std::vector<double> ft = zero_phase_lowpass(ch, cutoff, rate);
    for (std::size_t k = 0; k < n; ++k) data.tau[k](i) = ft[k];
  }
  data.has_derivatives = true;
  // The filter's edges (about two time constants, 2 / cutoff) carry the reflection's
  // curvature error into q̈: drop them.
  const std::size_t trim = static_cast<std::size_t>(
      std::min(static_cast<double>((n - 5) / 2), std::ceil(2.0 * rate / cutoff)));
  auto cut = [&](auto& v) {
    v.erase(v.end() - static_cast<std::ptrdiff_t>(trim), v.end());
    v.erase(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(trim));
  };
  cut(data.t);
  cut(data.q);
  cut(data.qd);
  cut(data.qdd);
  cut(data.tau);
}

void differentiate_logged_velocity(IdentificationData& data) {
  const std::size_t n = data.size();
  if (n < 3) throw Error("differentiate_logged_velocity: at least 3 samples are needed");
  if (data.qd.size() != n) throw Error("differentiate_logged_velocity: the log has no joint velocities");
  const double h = (data.t.back() - data.t.front()) / static_cast<double>(n - 1);
  for (std::size_t k = 1; k < n; ++k)
    if (std::abs(data.t[k] - data.t[k - 1] - h) > 1e-6 * h)
      throw Error("differentiate_logged_velocity: the time step must be uniform (row " +
                  std::to_string(k + 2) + ")");
  // q̈_k = (q̇_{k+1} − q̇_{k−1}) / 2h, error h² q⁽⁴⁾ / 6; the two end samples have no
  // centred difference and are dropped.
  data.qdd.assign(n, Vector<double, 4>::Zero());
  for (std::size_t k = 1; k + 1 < n; ++k) data.qdd[k] = (data.qd[k + 1] - data.qd[k - 1]) / (2.0 * h);
  auto cut = [&](auto& v) {
    v.pop_back();
    v.erase(v.begin());
  };
  cut(data.t);
  cut(data.q);
  cut(data.qd);
  cut(data.qdd);
  cut(data.tau);
  data.has_derivatives = true;
}

}  // namespace robotune
