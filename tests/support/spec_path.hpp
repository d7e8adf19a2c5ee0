#pragma once
// An independent implementation of the seed path of spec §5, for tests.

#include <cmath>
#include <vector>

#include <Eigen/Core>

namespace robotune::testing {

using Vec3d = Eigen::Vector3d;

// ------------------------------------------------------------------ an independent §5
// Written from the spec's formulas as printed: a = k 4L/T², tc = T/2 − ½√((T²a − 4L)/a),
// s_j shifted by the accumulated advances Δt_j.
struct SpecPath {
  std::vector<Vec3d> p{{0, -0.8, 0}, {0, -0.8, 0.5}, {0.5, -0.6, 0.5}, {0.8, 0, 0.5}, {0.8, 0, 0}};
  std::vector<double> t{0.0, 0.6, 2.0, 3.4, 4.0};
  double k = 1.25, dt = 0.2;

  // s, ṡ, s̈ of segment j (1-based) at time τ since its own start.
  void law(int j, double tau, double& s, double& sd, double& sdd) const {
    const double L = (p[j] - p[j - 1]).norm(), T = t[j] - t[j - 1];
    const double a = k * 4 * L / (T * T);
    const double tc = T / 2 - 0.5 * std::sqrt((T * T * a - 4 * L) / a);
    s = sd = sdd = 0;
    if (tau <= 0) return;
    if (tau >= T) { s = L; return; }
    if (tau < tc) { s = 0.5 * a * tau * tau; sd = a * tau; sdd = a; }
    else if (tau < T - tc) { s = a * tc * (tau - tc / 2); sd = a * tc; }
    else { s = L - 0.5 * a * (T - tau) * (T - tau); sd = a * (T - tau); sdd = -a; }
  }
  void eval(double time, Vec3d& x, Vec3d& v, Vec3d& acc) const {
    x = p[0];
    v.setZero();
    acc.setZero();
    double advance = 0;
    for (int j = 1; j < 5; ++j) {
      if (j >= 2) advance += dt;
      double s, sd, sdd;
      law(j, time + advance - t[j - 1], s, sd, sdd);
      const Vec3d u = (p[j] - p[j - 1]).normalized();
      x += s * u;
      v += sd * u;
      acc += sdd * u;
    }
  }
};

}  // namespace robotune::testing
